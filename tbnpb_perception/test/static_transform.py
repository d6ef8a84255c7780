#!/usr/bin/python3
"""Publishes one static transform (tf2_ros.StaticTransformBroadcaster), for tests.

Parameters: ~parent, ~child, ~x, ~y, ~z [m], ~roll, ~pitch, ~yaw [rad] (child's orientation in parent, rotations
about fixed x, y, z in that order).
"""
import math

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped


def quaternion_from_rpy(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def main():
    rospy.init_node('static_transform')
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = rospy.get_param('~parent')
    t.child_frame_id = rospy.get_param('~child')
    t.transform.translation.x = rospy.get_param('~x', 0.0)
    t.transform.translation.y = rospy.get_param('~y', 0.0)
    t.transform.translation.z = rospy.get_param('~z', 0.0)
    q = quaternion_from_rpy(rospy.get_param('~roll', 0.0), rospy.get_param('~pitch', 0.0), rospy.get_param('~yaw', 0.0))
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = q
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(t)
    rospy.spin()


if __name__ == '__main__':
    main()
