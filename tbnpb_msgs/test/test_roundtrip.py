#!/usr/bin/python3
"""Round-trips every tbnpb_msgs message, service and action through the C++ echo node."""
import threading
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import Point, PointStamped, Vector3

from tbnpb_common.goal_client import GoalClient
from tbnpb_msgs.msg import (GraspingState, GraspRequest, GraspState, ReachToolTipAction, ReachToolTipGoal,
                            ReachToolTipResult, ToolTipSample)
from tbnpb_msgs.srv import (ApplyDisturbance, EstimateToolTip, GetModelInfo, JointToMuscle,
                            SetGraspState, SetParametricBias, UpdateGraspingState)

TIMEOUT = 10.0  # [s] for every wait: the echo node answers in milliseconds


def make_sample(i):
    s = ToolTipSample()
    s.header.stamp = rospy.Time(100, i)
    s.header.frame_id = 'base_link'
    s.joint_names = ['r_shoulder_pan_joint', 'r_elbow_flex_joint']
    s.u = [0.1 * i, -1.0 / 3.0]
    s.tip = Point(0.8, -0.1 * i, 1.6)
    s.grasp_label = 'l500_phi%d' % (30 * i)
    return s


def arrives(items, timeout=TIMEOUT):
    """True once `items` is not empty: feedback is published before the result, but actionlib
    does not order the two topics."""
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    while not items and rospy.Time.now() < deadline:
        rospy.sleep(0.05)
    return bool(items)


class RoundTrip(unittest.TestCase):

    def echo(self, name, msg_type, msg):
        """Publish `msg` on echo/<name>_in until it comes back on echo/<name>_out."""
        got = []
        event = threading.Event()

        def cb(m):
            got.append(m)
            event.set()

        sub = rospy.Subscriber('echo/%s_out' % name, msg_type, cb)
        pub = rospy.Publisher('echo/%s_in' % name, msg_type, queue_size=1, latch=True)
        deadline = rospy.Time.now() + rospy.Duration(TIMEOUT)
        while not event.wait(0.2):
            self.assertLess(rospy.Time.now(), deadline, 'no echo of %s within %.0f s' % (name, TIMEOUT))
            pub.publish(msg)
        sub.unregister()
        pub.unregister()
        back = got[0]
        if hasattr(back, 'header'):
            msg.header.seq = back.header.seq  # rospy numbers headers as it publishes
        return back

    def service(self, name, srv_type):
        rospy.wait_for_service('echo/' + name, timeout=TIMEOUT)
        return rospy.ServiceProxy('echo/' + name, srv_type)

    def test_messages(self):
        s = make_sample(2)
        self.assertEqual(self.echo('tool_tip_sample', ToolTipSample, s), s)

        g = GraspingState()
        g.header.frame_id = 'base_link'
        g.p = [0.125, -2.5e-8]
        g.nearest_label = 'l700_phi60'
        g.nearest_distance = float('inf')
        g.buffered_samples = 17
        g.buffer_capacity = 20
        g.updater_active = True
        g.update_mode = 'p'
        g.update_count = 4294967295
        g.mean_residual = 0.0195
        self.assertEqual(self.echo('grasping_state', GraspingState, g), g)

        gs = GraspState(tool_type=GraspState.TOOL_CONNECTED, l_tool=0.5, phi_tool=0.5235987755982988,
                        psi_tool=-0.1, label='l500_phi30')
        self.assertEqual(self.echo('grasp_state', GraspState, gs), gs)

        r = GraspRequest(label='l300_phi30', description='hold the duster 300 mm from its end, tilted 30 deg',
                         index=2, count=6, tool_type=GraspState.TOOL_NORMAL, l_tool=0.3,
                         phi_tool=0.5235987755982988, psi_tool=0.0)
        r.header.stamp = rospy.Time(12, 5)
        self.assertEqual(self.echo('grasp_request', GraspRequest, r), r)

    def test_estimate(self):
        res = self.service('estimate', EstimateToolTip)(u=[0.1, 0.2, 0.3, 0.4], p=[1.5, -2.0])
        self.assertTrue(res.success, res.message)
        self.assertEqual((res.tip.x, res.tip.y, res.tip.z), (0.1, 0.2, 0.3))
        self.assertEqual(list(res.jacobian), [0.1, 0.2, 0.3, 0.4] * 3)
        self.assertEqual(list(res.p), [1.5, -2.0])
        self.assertEqual(res.frame_id, 'echo_frame')
        bad = self.service('estimate', EstimateToolTip)(u=[0.1], p=[])
        self.assertFalse(bad.success)
        self.assertIn('at least 3', bad.message)
        self.assertEqual(len(bad.jacobian), 0)

    def test_update(self):
        samples = [make_sample(i) for i in range(3)]
        res = self.service('update', UpdateGraspingState)(samples=samples, reset=True, run_update=False)
        self.assertTrue(res.success)
        self.assertEqual(res.message, 'l500_phi60')
        self.assertEqual(list(res.p), [s.tip.x + s.tip.y + s.tip.z for s in samples])
        self.assertEqual((res.loss_before, res.loss_after, res.buffered_samples), (1.0, 0.0, 3))

    def test_set_parametric_bias_and_model_info(self):
        set_pb = self.service('set_parametric_bias', SetParametricBias)
        res = set_pb(p=[0.5, 0.25], label='l300_phi0', clear_buffer=False)
        self.assertTrue(res.success)
        self.assertEqual(res.message, 'l300_phi0')
        self.assertEqual(list(res.p), [0.5, 0.25])
        info = self.service('get_model_info', GetModelInfo)()
        self.assertTrue(info.success)
        self.assertEqual(list(info.layer_sizes), [9, 300, 300, 300, 300, 300, 3])
        self.assertEqual((info.dim_u, info.dim_p, info.activation), (7, 2, 'tanh'))
        self.assertEqual(list(info.labels), ['l300_phi0', 'l500_phi30'])
        self.assertEqual(list(info.pb_table), [0.25, -0.5, 1.0 / 3.0, 1e-300])
        self.assertEqual(len(info.input_mean), info.dim_u + info.dim_p)
        self.assertEqual(list(info.output_std), [0.1, 0.2, 0.3])

    def test_simulator_services(self):
        res = self.service('set_grasp_state', SetGraspState)(tool_type='connected', l_tool=0.7, phi_tool=0.5,
                                                             psi_tool=-0.25)
        self.assertTrue(res.success)
        self.assertEqual(res.message, 'connected 0.500000 -0.250000')
        res = self.service('apply_disturbance', ApplyDisturbance)(
            force=Vector3(1.0, 2.0, 3.0), frame_id='r_gripper_tool_frame', duration=0.5, slip_to_target=True,
            target_l_tool=0.3, target_phi_tool=0.0, target_psi_tool=0.0)
        self.assertTrue(res.success)
        self.assertTrue(res.slipped)
        self.assertEqual(res.message, 'r_gripper_tool_frame')
        self.assertEqual(res.grasp_after.tool_type, GraspState.TOOL_CONNECTED)
        self.assertEqual((res.grasp_after.l_tool, res.grasp_after.phi_tool, res.grasp_after.psi_tool),
                         (1.3, 2.0, 3.0))
        self.assertEqual(res.grasp_after.label, '0.500000')

    def test_joint_to_muscle(self):
        srv = self.service('joint_to_muscle', JointToMuscle)
        res = srv(joint_names=['elbow', 'wrist'], joint_angles=[0.25, -1.5])
        self.assertTrue(res.success)
        self.assertEqual(list(res.muscle_names), ['elbow_muscle', 'wrist_muscle'])
        self.assertEqual(list(res.muscle_lengths), [0.5, -3.0])
        bad = srv(joint_names=['elbow'], joint_angles=[])
        self.assertFalse(bad.success)
        self.assertEqual(len(bad.muscle_names), 0)

    def test_reach_action(self):
        client = GoalClient('echo/reach', ReachToolTipAction)
        self.assertTrue(client.wait_for_server(TIMEOUT), 'no echo/reach server')
        target = PointStamped()
        target.header.frame_id = 'base_footprint'
        target.point = Point(0.8, -0.1, 1.6)
        goal = ReachToolTipGoal(target=target, constraint=ReachToolTipGoal.CONSTRAINT_NEAR_REFERENCE,
                                reference_command=[0.1] * 7, alpha=0.3, joint_weights=[2.0] + [1.0] * 6,
                                execute=True, gamma_max=0.5, line_search_size=30, iterations=10)
        feedback = []
        g = client.call(goal, TIMEOUT, feedback_cb=feedback.append)
        self.assertFalse(g.timed_out, 'no reach result')
        res = g.result
        self.assertTrue(res.success)
        self.assertEqual(res.error_code, ReachToolTipResult.SUCCESS)
        self.assertEqual(res.message, 'near_reference')
        self.assertEqual(list(res.command), [0.1] * 7)
        self.assertEqual(res.estimated_tip.header.frame_id, 'base_footprint')
        self.assertEqual(res.estimated_tip.point, target.point)
        self.assertEqual((res.final_loss, res.tip_error, res.iterations), (0.5, 2.0, 30))
        self.assertTrue(arrives(feedback), 'no reach feedback')
        self.assertEqual((feedback[0].iteration, feedback[0].loss), (10, 0.3))
        self.assertEqual(feedback[0].estimated_tip.point, target.point)

        goal.constraint = 'bad'
        g = client.call(goal, TIMEOUT)
        self.assertFalse(g.timed_out, 'no reach result for a bad goal')
        self.assertEqual(g.status, actionlib.GoalStatus.ABORTED)
        self.assertEqual(g.result.error_code, ReachToolTipResult.INVALID_GOAL)
        self.assertIn('bad', g.text)

    def test_goals_answered_at_once_are_never_lost(self):
        # the echo server answers on arrival: the case where SimpleActionClient can drop a
        # result that arrives before its send_goal returns (tbnpb_common.goal_client)
        client = GoalClient('echo/reach', ReachToolTipAction)
        self.assertTrue(client.wait_for_server(TIMEOUT), 'no echo/reach server')
        for k in range(100):
            goal = ReachToolTipGoal(constraint=ReachToolTipGoal.CONSTRAINT_NONE, iterations=0, line_search_size=k)
            goal.target.header.frame_id = 'base_link'
            g = client.call(goal, 5.0)
            self.assertFalse(g.timed_out, 'goal %d was not answered within 5 s' % k)
            self.assertEqual(g.status, actionlib.GoalStatus.SUCCEEDED, g.text)
            self.assertEqual(g.result.iterations, k)


if __name__ == '__main__':
    rospy.init_node('test_roundtrip')
    rostest.rosrun('tbnpb_msgs', 'roundtrip', RoundTrip)
