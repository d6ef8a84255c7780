#!/usr/bin/python3
"""Test helper: relays /joint_states to ~output with the continuous joints turned by whole turns, as
a real PR2 reports them (unwrapped: r_forearm_roll_joint + 2 pi, r_wrist_roll_joint - 4 pi)."""
import math

import rospy
from sensor_msgs.msg import JointState

TURNS = {'r_forearm_roll_joint': 1, 'r_wrist_roll_joint': -2}


def main():
    rospy.init_node('unwrap_relay')
    pub = rospy.Publisher('~output', JointState, queue_size=10)

    def relay(msg):
        msg.position = [q + 2 * math.pi * TURNS.get(n, 0) for n, q in zip(msg.name, msg.position)]
        pub.publish(msg)

    rospy.Subscriber('/joint_states', JointState, relay, queue_size=10, tcp_nodelay=True)
    rospy.spin()


if __name__ == '__main__':
    main()
