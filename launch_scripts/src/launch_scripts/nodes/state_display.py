"""Shows the learning node's grasping state in rviz: a PB plot panel and a status text.

Publishes a visualization_msgs/MarkerArray (latched) on ~output_topic (default
/tbnpb/state_markers):

  ns pb_panel   a small vertical panel in ~panel_frame beside the robot: background, axes, the
                trained PB table points with their labels (e.g. l500_phi30), the trajectory of p
                over time (LINE_STRIP, at most ~trajectory_length points) and the current p
                (orange sphere); the nearest trained state's label is drawn orange too; with the
                Gauss-Newton updater, the confidence of p: the 2-sigma ellipse of its covariance
                (GraspingState.p_covariance, the plotted components) around the current p
                (orange LINE_STRIP, removed when the updater gives no covariance).
  ns pb_status  a TEXT_VIEW_FACING text above the panel: nearest label and distance, p, buffered
                samples / capacity, update mode, update count, the updater's mean residual and
                the tip estimation error |estimated - ground truth| and |estimated - measured| [mm].
  ns target     the controller's target tip (a sphere), when one was heard.

PB is 2-D on the PR2. With dim(p) != 2 the panel plots the first two components (p[0] alone
against 0 when dim(p) == 1) and the text says so. Input that cannot be shown (non-finite p, a
size that does not match the model, non-finite tips) is skipped with a throttled warning.

Subscribes (absolute names, each a parameter):
  ~grasping_state_topic  tbnpb_msgs/GraspingState (default /tbnpb/grasping_state, latched)
  ~estimated_topic       geometry_msgs/PointStamped (default /tbnpb/estimated_tool_tip)
  ~measured_topic        geometry_msgs/PointStamped (default /tool_tip/measured)
  ~ground_truth_topic    geometry_msgs/PointStamped (default /tbnpb_sim/ground_truth/tool_tip;
                         empty: not used)
  ~target_topic          geometry_msgs/PointStamped (default /tbnpb/controller/target, the
                         controller's streamed target; empty: not used)
Service: ~model_info_service (default /tbnpb/learning/get_model_info, tbnpb_msgs/GetModelInfo),
called once for the PB table and labels; retried every second in the background until it
answers with success, the display works without the table meanwhile.
Diagnostics (/diagnostics every ~diagnostic_period s of wall time): "state_display: inputs" (the
grasping states shown and skipped, WARN with the reason when one was skipped since the last
report, the age of the last one, the estimated tip's error against the ground truth and the
measured tip [mm], as the text shows them, -1 without tips to compare) and "state_display: model"
(WARN until the PB table is in).

Other parameters:
  ~panel_frame        frame of the panel (default base_link)
  ~panel_origin       [x, y, z] of the panel's centre in ~panel_frame [m] (default [0.05, 0.9, 1.3]:
                      left of the PR2's torso)
  ~panel_yaw          direction the panel faces, about z of ~panel_frame [rad] (default 0.95:
                      towards the view of launch_scripts/rviz/pr2_demo.rviz)
  ~panel_size         side of the square panel [m] (default 0.5)
  ~trajectory_length  points of p kept for the trajectory (default 500)
  ~rate               marker publishing rate [Hz] (default 5)
  ~max_tip_age        tips older than this are not compared [s] (default 1.0)
  ~max_pair_dt        an estimated and a reference tip are compared only when their stamps
                      are this close [s] (default 0.25)
"""
import collections
import math
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import Point, PointStamped, Pose, Quaternion
from std_msgs.msg import ColorRGBA
from tbnpb_msgs.msg import GraspingState
from tbnpb_msgs.srv import GetModelInfo
from visualization_msgs.msg import Marker, MarkerArray

from launch_scripts.node_diagnostics import report_on_wall_clock

# Colours (r, g, b, a). The screenshot test looks for TRAJECTORY and CURRENT pixels.
PANEL_BG = (0.10, 0.12, 0.22, 0.95)
AXES = (0.85, 0.85, 0.85, 1.0)
TABLE = (0.92, 0.92, 0.92, 1.0)
LABEL = (0.80, 0.80, 0.80, 1.0)
TRAJECTORY = (0.0, 0.85, 1.0, 1.0)  # cyan
CURRENT = (1.0, 0.55, 0.0, 1.0)  # orange
TEXT = (1.0, 1.0, 1.0, 1.0)
TARGET = (0.3, 1.0, 0.3, 0.9)
ELLIPSE_SIGMA = 2.0  # the confidence ellipse's radius in standard deviations (about 86 % of a 2-D normal)
ELLIPSE_POINTS = 48


# ---- pure part: no master needed --------------------------------------------------------------

def finite(values):
    return all(math.isfinite(v) for v in values)


def check_p(p, dim_p):
    """None when p can be shown, else a sentence saying why not. dim_p: the model's, or None."""
    if len(p) == 0:
        return 'empty p'
    if dim_p is not None and len(p) != dim_p:
        return 'p has %d values, the model has dim(p) %d' % (len(p), dim_p)
    if not finite(p):
        return 'non-finite p %s' % (list(p),)
    return None


def parse_table(labels, pb_table, dim_p):
    """[(label, (a, b, ...)), ...] from a GetModelInfo answer; raises ValueError when inconsistent."""
    if dim_p <= 0:
        raise ValueError('dim_p is %d' % dim_p)
    if len(pb_table) != len(labels) * dim_p:
        raise ValueError('pb_table has %d values for %d labels of dim(p) %d' % (len(pb_table), len(labels), dim_p))
    if not finite(pb_table):
        raise ValueError('pb_table has non-finite values')
    return [(lab, tuple(pb_table[k * dim_p:(k + 1) * dim_p])) for k, lab in enumerate(labels)]


def plane2(p):
    """The two plotted components of p (p[0] against 0 when dim(p) == 1)."""
    return (p[0], p[1]) if len(p) >= 2 else (p[0], 0.0)


class PanelMap:
    """Maps PB values to panel coordinates: local (0, horizontal, vertical) [m] around the centre.

    The range is the bounding box of the given points with a margin, the same for both axes'
    fraction of the panel (the axes keep their own scales: PB is unitless)."""

    def __init__(self, points, size, margin=0.15):
        pts = [plane2(p) for p in points] or [(0.0, 0.0)]
        self.lo = [min(q[i] for q in pts) for i in (0, 1)]
        self.hi = [max(q[i] for q in pts) for i in (0, 1)]
        for i in (0, 1):
            span = self.hi[i] - self.lo[i]
            pad = margin * span if span > 1e-9 else 0.5
            self.lo[i] -= pad
            self.hi[i] += pad
        self.half = 0.5 * size * 0.8  # the plot area: 80 % of the panel

    def __call__(self, p):
        q = plane2(p)
        u = [-self.half + 2 * self.half * (q[i] - self.lo[i]) / (self.hi[i] - self.lo[i]) for i in (0, 1)]
        return Point(0.0, u[0], u[1])


def fmt_vec(p, digits=3):
    return '[' + ', '.join('%.*f' % (digits, v) for v in p) + ']'


def status_text(state, dim_p_note, errors, model_note):
    """The lines of the status text. state: GraspingState; errors: {'ground truth': m or None, ...}."""
    lines = ['grasping state p (PB)' + dim_p_note]
    if state is None:
        lines.append('waiting for /tbnpb/grasping_state')
    else:
        if state.nearest_label:
            lines.append('nearest %s  (distance %.3f)' % (state.nearest_label, state.nearest_distance))
        else:
            lines.append('nearest: (no PB table)')
        lines.append('p = ' + fmt_vec(state.p))
        lines.append('buffer %d/%d  mode %s  updates %d%s' % (
            state.buffered_samples, state.buffer_capacity, state.update_mode or '?', state.update_count,
            ' (active)' if state.updater_active else ''))
        if math.isfinite(state.mean_residual):
            lines.append('mean residual %.1f mm' % (1000.0 * state.mean_residual))
    err = ['tip error %.1f mm vs %s' % (1000.0 * e, name) for name, e in errors if e is not None]
    lines.extend(err or ['tip error: no tips to compare'])
    if model_note:
        lines.append(model_note)
    return '\n'.join(lines)


def rgba(c):
    return ColorRGBA(*c)


def yaw_quaternion(yaw):
    return Quaternion(0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))


def confidence_ellipse(p, covariance, sigma=ELLIPSE_SIGMA, n=ELLIPSE_POINTS):
    """The closed outline [(p0, p1)] of the sigma ellipse of p's plotted components, or [] when the
    covariance is missing, of the wrong size, not finite or not positive definite."""
    dim = len(p)
    if dim < 2 or len(covariance) != dim * dim or not finite(covariance):
        return []
    a, b, d = covariance[0], covariance[1], covariance[dim + 1]  # the plotted 2x2 block, symmetric
    # its Cholesky factor L (a 2x2 lower triangle): the outline is p + sigma * L (cos t, sin t)
    if not (a > 0 and a * d - b * b > 0):
        return []
    l00 = math.sqrt(a)
    l10 = b / l00
    l11 = math.sqrt(d - l10 * l10)
    out = []
    for k in range(n + 1):
        c, s = math.cos(2 * math.pi * k / n), math.sin(2 * math.pi * k / n)
        out.append((p[0] + sigma * l00 * c, p[1] + sigma * (l10 * c + l11 * s)))
    return out


def panel_markers(frame, origin, yaw, size, table, trajectory, current, nearest_label, text, stamp, covariance=()):
    """The MarkerArray of the panel and the text. table: [(label, p)], trajectory: [p], current: p or None,
    covariance: of p (row-major dim(p) x dim(p); empty: none)."""
    pose = Pose(Point(*origin), yaw_quaternion(yaw))
    ellipse = confidence_ellipse(current, list(covariance)) if current is not None else []
    pm = PanelMap([p for _, p in table] + list(trajectory) + ([current] if current is not None else []), size)
    out = MarkerArray()

    def marker(ns, mid, mtype, color, scale):
        m = Marker()
        m.header.frame_id = frame
        m.header.stamp = stamp
        m.ns, m.id, m.type, m.action = ns, mid, mtype, Marker.ADD
        m.pose = pose
        m.scale.x, m.scale.y, m.scale.z = scale
        m.color = rgba(color)
        out.markers.append(m)
        return m

    bg = marker('pb_panel', 0, Marker.CUBE, PANEL_BG, (0.004, size, size))
    bg.pose = Pose(Point(*origin), pose.orientation)
    # axes along the bottom and left edges of the plot area, 2 mm in front of the background
    h = pm.half
    axes = marker('pb_panel', 1, Marker.LINE_LIST, AXES, (0.004, 0, 0))
    axes.points = [Point(0.01, -h, -h), Point(0.01, h, -h), Point(0.01, -h, -h), Point(0.01, -h, h)]
    for k, (name, at) in enumerate((('p[0]', Point(0.01, h, -h - 0.03)), ('p[1]', Point(0.01, -h - 0.04, h)))):
        t = marker('pb_panel', 2 + k, Marker.TEXT_VIEW_FACING, AXES, (0, 0, 0.025))
        t.text = name
        t.pose = Pose(local_to_frame(origin, yaw, at), pose.orientation)
    pts = marker('pb_panel', 4, Marker.SPHERE_LIST, TABLE, (0.018, 0.018, 0.018))
    pts.points = [at_front(pm(p), 0.012) for _, p in table]
    if not pts.points:  # no table (yet): nothing to draw
        pts.action = Marker.DELETE
    traj = marker('pb_panel', 5, Marker.LINE_STRIP, TRAJECTORY, (0.006, 0, 0))
    traj.points = [at_front(pm(p), 0.015) for p in trajectory]
    if len(traj.points) < 2:  # a LINE_STRIP needs two points: remove it instead
        traj.action = Marker.DELETE
        traj.points = []
    cur = marker('pb_panel', 6, Marker.SPHERE, CURRENT, (0.045, 0.045, 0.045))
    if current is None:
        cur.action = Marker.DELETE
    else:
        cur.pose = Pose(local_to_frame(origin, yaw, at_front(pm(current), 0.02)), pose.orientation)
    ell = marker('pb_panel', 7, Marker.LINE_STRIP, CURRENT, (0.004, 0, 0))
    # the range stays the table's and the trajectory's: a wide ellipse (p barely determined) is
    # clipped to the panel
    ell.points = [Point(0.018, min(max(q.y, -0.5 * size), 0.5 * size), min(max(q.z, -0.5 * size), 0.5 * size))
                  for q in map(pm, ellipse)]
    if not ell.points:
        ell.action = Marker.DELETE
    for k, (label, p) in enumerate(table):
        t = marker('pb_labels', k, Marker.TEXT_VIEW_FACING, CURRENT if label == nearest_label else LABEL,
                   (0, 0, 0.022))
        t.text = label
        q = pm(p)
        t.pose = Pose(local_to_frame(origin, yaw, Point(0.012, q.y, q.z + 0.022)), pose.orientation)
    st = marker('pb_status', 0, Marker.TEXT_VIEW_FACING, TEXT, (0, 0, 0.035))
    st.text = text
    n_lines = text.count('\n') + 1
    # centred a little left of the panel's centre: the longest lines reach past its right edge
    st.pose = Pose(local_to_frame(origin, yaw, Point(0.0, -0.1 * size, 0.5 * size + 0.03 + 0.022 * n_lines)),
                   pose.orientation)
    return out


def at_front(q, dx):
    return Point(dx, q.y, q.z)


def local_to_frame(origin, yaw, q):
    """A panel-local point (x out of the panel, y right, z up) in the panel frame."""
    c, s = math.cos(yaw), math.sin(yaw)
    return Point(origin[0] + c * q.x - s * q.y, origin[1] + s * q.x + c * q.y, origin[2] + q.z)


# ---- ROS shell --------------------------------------------------------------------------------

class StateDisplay:
    def __init__(self):
        self.lock = threading.Lock()
        self.frame = rospy.get_param('~panel_frame', 'base_link')
        self.origin = [float(v) for v in rospy.get_param('~panel_origin', [0.05, 0.9, 1.3])]
        self.yaw = float(rospy.get_param('~panel_yaw', 0.95))
        self.size = float(rospy.get_param('~panel_size', 0.5))
        length = int(rospy.get_param('~trajectory_length', 500))
        rate = float(rospy.get_param('~rate', 5.0))
        self.max_tip_age = float(rospy.get_param('~max_tip_age', 1.0))
        self.max_pair_dt = float(rospy.get_param('~max_pair_dt', 0.25))
        valid = len(self.origin) == 3 and finite(self.origin + [self.yaw]) and self.size > 0 and length >= 2
        if not (valid and rate > 0):
            rospy.logfatal('state_display: need ~panel_origin [x, y, z], a finite ~panel_yaw, ~panel_size > 0, '
                           '~trajectory_length >= 2 and ~rate > 0')
            raise SystemExit(2)
        self.trajectory = collections.deque(maxlen=length)
        self.state = None  # last valid GraspingState
        self.table = []  # [(label, p)]
        self.dim_p = None  # from the model, once known
        self.model_note = 'model info: waiting for the learning node'
        self.tips = {}  # name -> (PointStamped, receipt time)
        self.target = None
        # the diagnostics' counts (under lock)
        self.shown = self.skipped = self.reported_skipped = 0
        self.last_skip = ''
        self.last_state_wall = None
        self.service = rospy.get_param('~model_info_service', '/tbnpb/learning/get_model_info')
        try:
            report_on_wall_clock(rospy.get_name(), [('inputs', self.diagnose_inputs), ('model', self.diagnose_model)])
        except ValueError as e:
            rospy.logfatal('state_display: %s' % e)
            raise SystemExit(2)

        self.pub = rospy.Publisher(rospy.get_param('~output_topic', '/tbnpb/state_markers'), MarkerArray,
                                   queue_size=1, latch=True)
        rospy.Subscriber(rospy.get_param('~grasping_state_topic', '/tbnpb/grasping_state'), GraspingState,
                         self.on_state, queue_size=10)
        for name, param, default in (('estimated', '~estimated_topic', '/tbnpb/estimated_tool_tip'),
                                     ('measured', '~measured_topic', '/tool_tip/measured'),
                                     ('ground truth', '~ground_truth_topic', '/tbnpb_sim/ground_truth/tool_tip')):
            topic = rospy.get_param(param, default)
            if topic:
                rospy.Subscriber(topic, PointStamped, self.on_tip, callback_args=name, queue_size=5)
        target_topic = rospy.get_param('~target_topic', '/tbnpb/controller/target')
        if target_topic:
            rospy.Subscriber(target_topic, PointStamped, self.on_target, queue_size=1)
        threading.Thread(target=self.fetch_model_info, args=(self.service,), daemon=True).start()
        self.timer = rospy.Timer(rospy.Duration(1.0 / rate), self.publish)

    def fetch_model_info(self, service):
        """Calls the service until it answers with success (every second), then stops."""
        proxy = rospy.ServiceProxy(service, GetModelInfo)
        while not rospy.is_shutdown():
            try:
                proxy.wait_for_service(timeout=1.0)
                res = proxy()
            except (rospy.ROSException, rospy.ServiceException) as e:
                rospy.logdebug_throttle(10.0, 'state_display: %s not available yet: %s' % (service, e))
                rospy.sleep(0.5)
                continue
            if not res.success:
                rospy.logwarn_throttle(10.0, 'state_display: %s: %s (retrying)' % (service, res.message))
                rospy.sleep(1.0)
                continue
            try:
                table = parse_table(res.labels, res.pb_table, res.dim_p)
            except ValueError as e:
                rospy.logwarn('state_display: ignoring the PB table of %s: %s' % (res.model_path, e))
                table = []
            with self.lock:
                self.table = table
                self.dim_p = int(res.dim_p)
                self.model_note = ''
                # drop the trajectory points of another size than the model's
                kept = [p for p in self.trajectory if len(p) == self.dim_p]
                self.trajectory.clear()
                self.trajectory.extend(kept)
            rospy.loginfo('state_display: model %s, dim(p) %d, %d trained states',
                          res.model_path, res.dim_p, len(table))
            return

    def on_state(self, msg):
        with self.lock:
            why = check_p(msg.p, self.dim_p)
            if why is None and self.dim_p is None and self.trajectory and len(self.trajectory[-1]) != len(msg.p):
                why = 'p has %d values, earlier ones had %d' % (len(msg.p), len(self.trajectory[-1]))
            if why is not None:
                self.skipped += 1
                self.last_skip = why
                rospy.logwarn_throttle(5.0, 'state_display: skipping a grasping state: %s' % why)
                return
            self.shown += 1
            self.last_state_wall = time.monotonic()
            p = tuple(msg.p)
            if not self.trajectory or max(abs(a - b) for a, b in zip(p, self.trajectory[-1])) > 1e-12:
                self.trajectory.append(p)
            self.state = msg

    def diagnose_inputs(self, stat):
        with self.lock:
            new = self.skipped - self.reported_skipped
            self.reported_skipped = self.skipped
            if new > 0:
                stat.summary(DiagnosticStatus.WARN, '%d grasping states skipped since the last report (last: %s)' % (
                    new, self.last_skip))
            elif self.shown == 0:
                stat.summary(DiagnosticStatus.OK, 'no grasping state yet')
            else:
                stat.summary(DiagnosticStatus.OK, '%d grasping states shown' % self.shown)
            stat.add('grasping states shown', self.shown)
            stat.add('grasping states skipped', self.skipped)
            stat.add('last skipped', self.last_skip)
            stat.add('grasping state age [s]',
                     time.monotonic() - self.last_state_wall if self.last_state_wall is not None else -1.0)
            # what the text shows, as values: -1 where there are no tips to compare
            for name, e in self.tip_errors():
                stat.add('tip error vs %s [mm]' % name, 1000.0 * e if e is not None else -1.0)
        return stat

    def diagnose_model(self, stat):
        with self.lock:
            if self.dim_p is None:
                stat.summary(DiagnosticStatus.WARN, 'no PB table yet: waiting for %s' % self.service)
            else:
                stat.summary(DiagnosticStatus.OK, 'dim(p) %d, %d trained states' % (self.dim_p, len(self.table)))
            stat.add('service', self.service)
            stat.add('trained states', len(self.table))
        return stat

    def on_tip(self, msg, name):
        v = (msg.point.x, msg.point.y, msg.point.z)
        if not finite(v):
            rospy.logwarn_throttle(5.0, 'state_display: skipping a non-finite %s tip' % name)
            return
        with self.lock:
            self.tips[name] = (msg, rospy.get_time())

    def on_target(self, msg):
        if not finite((msg.point.x, msg.point.y, msg.point.z)):
            rospy.logwarn_throttle(5.0, 'state_display: skipping a non-finite target')
            return
        with self.lock:
            self.target = msg

    def tip_errors(self):
        """[(reference name, |estimated - reference| [m] or None)] for ground truth and measured."""
        now = rospy.get_time()
        fresh = {k: m for k, (m, t) in self.tips.items() if now - t <= self.max_tip_age}
        est = fresh.get('estimated')
        out = []
        for ref_name in ('ground truth', 'measured'):
            ref = fresh.get(ref_name)
            e = None
            if est is not None and ref is not None and est.header.frame_id == ref.header.frame_id and \
                    abs((est.header.stamp - ref.header.stamp).to_sec()) <= self.max_pair_dt:
                e = math.sqrt((est.point.x - ref.point.x) ** 2 + (est.point.y - ref.point.y) ** 2 +
                              (est.point.z - ref.point.z) ** 2)
            elif est is not None and ref is not None and est.header.frame_id != ref.header.frame_id:
                rospy.logwarn_throttle(10.0, 'state_display: estimated tip in %s, %s tip in %s: not compared' % (
                    est.header.frame_id, ref_name, ref.header.frame_id))
            out.append((ref_name, e))
        return out

    def publish(self, _event=None):
        with self.lock:
            dim = len(self.state.p) if self.state is not None else self.dim_p
            note = ''
            if dim is not None and dim != 2:
                note = ' (dim %d: plotting %s)' % (dim, 'p[0], p[1]' if dim > 2 else 'p[0] against 0')
            text = status_text(self.state, note, self.tip_errors(), self.model_note)
            current = self.trajectory[-1] if self.trajectory else None
            nearest = self.state.nearest_label if self.state is not None else ''
            covariance = list(self.state.p_covariance) if self.state is not None else []
            arr = panel_markers(self.frame, self.origin, self.yaw, self.size, self.table, list(self.trajectory),
                                current, nearest, text, rospy.Time(0), covariance)
            if self.target is not None:
                m = Marker()
                m.header.frame_id = self.target.header.frame_id
                m.ns, m.id, m.type, m.action = 'target', 0, Marker.SPHERE, Marker.ADD
                m.pose = Pose(self.target.point, Quaternion(0, 0, 0, 1))
                m.scale.x = m.scale.y = m.scale.z = 0.04
                m.color = rgba(TARGET)
                arr.markers.append(m)
        self.pub.publish(arr)


def main():
    rospy.init_node('state_display')
    StateDisplay()
    rospy.spin()


def run():
    """The entry point of scripts/state_display."""
    main()
