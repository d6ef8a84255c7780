#!/usr/bin/python3
"""The replay's time per recorded minute on a robot-like bag.

Writes a bag of MINUTES minutes as a PR2 run records it for the learning node: /joint_states at
100 Hz (the arm's seven joints moving on slow sines, and the rest of the robot's joints beside
them) and /tool_tip/measured at 15 Hz (the head camera's rate), then runs `replay` on it with the
paper's network (5 x 300, trained for one epoch on the test data: its weights do not change the
cost) in mode p and in mode gauss_newton, and prints each run's figures.

  python3 tbnpb_learning/bench/replay_bench.py [--minutes 10] [--keep DIR] [--data D.bag]

Needs the package's test data (make tbnpb_learning_test_data) for the model's training set.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile

import rosbag
import roslib.packages
import rospkg
import rospy
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import JointState

ARM = ['r_shoulder_pan_joint', 'r_shoulder_lift_joint', 'r_upper_arm_roll_joint', 'r_elbow_flex_joint',
       'r_forearm_roll_joint', 'r_wrist_flex_joint', 'r_wrist_roll_joint']
OTHERS = ['l_%s' % n[2:] for n in ARM] + [
    'torso_lift_joint', 'head_pan_joint', 'head_tilt_joint', 'r_gripper_joint', 'l_gripper_joint']
WORKING = [-0.3, 0.3, -1.2, -1.6, 1.5, -0.8, 0.0]  # [rad] about the duster's working posture


def write_bag(path, minutes):
    t0 = rospy.Time(1700000000)
    n_js = int(minutes * 60 * 100)
    with rosbag.Bag(path, 'w') as bag:
        for i in range(n_js):
            t = t0 + rospy.Duration(i * 0.01)
            s = i * 0.01
            u = [w + 0.4 * math.sin(2 * math.pi * s / (7.0 + 1.3 * j)) for j, w in enumerate(WORKING)]
            bag.write('/joint_states', JointState(header=rospy.Header(stamp=t), name=ARM + OTHERS,
                                                  position=u + [0.0] * len(OTHERS)), t)
            if i % 7 == 3:  # ~15 Hz, 30 ms after the joint state it shows, received 50 ms later
                tip = PointStamped(header=rospy.Header(stamp=t - rospy.Duration(0.03), frame_id='base_link'))
                tip.point.x = 0.6 + 0.2 * math.sin(u[0]) * math.cos(u[1])
                tip.point.y = -0.2 + 0.2 * math.sin(u[3])
                tip.point.z = 0.8 + 0.2 * math.cos(u[5])
                bag.write('/tool_tip/measured', tip, t + rospy.Duration(0.02))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--minutes', type=float, default=10.0)
    ap.add_argument('--keep', help='keep the bag and the model in this directory')
    ap.add_argument('--data', help='the dataset the model is trained on (default: the test data\'s kinematic.bag)')
    a = ap.parse_args()
    rp = rospkg.RosPack()
    replay = roslib.packages.find_node('tbnpb_learning', 'replay')
    train = roslib.packages.find_node('tbnpb_learning', 'train')
    if not replay or not train:
        sys.exit('replay_bench: build the replay and train targets first')
    # the test data's kinematic dataset: build/tbnpb_learning/test_data beside devel/lib/tbnpb_learning
    data = a.data or os.path.normpath(os.path.join(os.path.dirname(replay[0]), '..', '..', '..', 'build',
                                                   'tbnpb_learning', 'test_data', 'kinematic.bag'))
    if not os.path.exists(data):
        sys.exit('replay_bench: no %s (make tbnpb_learning_test_data)' % data)
    work = a.keep or tempfile.mkdtemp(prefix='replay_bench_')
    os.makedirs(work, exist_ok=True)
    try:
        model = os.path.join(work, 'paper_size.tbnpb')
        if not os.path.exists(model):
            subprocess.run([train[0], '--data', data, '--out', model, '--epochs', '1', '--quiet'], check=True)
        bag = os.path.join(work, 'bench.bag')
        write_bag(bag, a.minutes)
        params = os.path.join(rp.get_path('tbnpb_learning'), 'config', 'updater.yaml')
        for mode in ('p', 'gauss_newton'):
            print('--- mode %s, %.0f recorded minutes' % (mode, a.minutes), flush=True)
            subprocess.run([replay[0], bag, '--model', model, '--params', params, '--mode', mode], check=True)
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == '__main__':
    main()
