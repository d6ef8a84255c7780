"""diagnostic_updater for the stack's Python nodes, as the C++ nodes have it: the statuses go to
/diagnostics every ~diagnostic_period [s] (default 1) of wall time, not ROS time, which stops
with a dead simulator, exactly when the report matters."""
import threading
import time

import diagnostic_updater
import rospy


def report_on_wall_clock(hardware_id, tasks):
    """An Updater of `tasks` [(name, fn(stat))], forced every ~diagnostic_period s of wall time in a
    daemon thread; raises ValueError on a period that is not > 0."""
    period = float(rospy.get_param('~diagnostic_period', 1.0))
    if not period > 0:
        raise ValueError("'~diagnostic_period' must be > 0 [s], not %r" % period)
    updater = diagnostic_updater.Updater()
    updater.setHardwareID(hardware_id)
    for name, fn in tasks:
        updater.add(name, fn)

    def loop():
        while not rospy.is_shutdown():
            time.sleep(period)
            try:
                updater.force_update()
            except rospy.ROSException:
                return  # shutting down
    threading.Thread(target=loop, daemon=True).start()
    return updater
