<?xml version="1.0"?>
<!-- tbnpb's PR2 model: the parts the method touches (base, torso lift, head with the Kinect
     frames, right arm with the PR2's joint names, axes, offsets and limits, gripper and
     r_gripper_tool_frame; the arm's and the torso's safety_controller soft limits are the real PR2's,
     pr2_description's, which a real arm's safety controllers enforce). Shapes are simple primitives; masses and inertias are plausible,
     not measured. Frame offsets of the head camera chain are approximate. -->
<robot name="pr2_tbnpb">
  <material name="white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
  <material name="black"><color rgba="0.15 0.15 0.15 1"/></material>
  <link name="base_footprint">
  </link>
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.28"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.28"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="116"/>
      <inertia ixx="5.65" ixy="0" ixz="0" iyy="5.67" iyz="0" izz="3.68"/>
    </inertial>
  </link>
  <link name="torso_lift_link">
    <visual>
      <origin xyz="-0.05 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.3 0.6 0.45"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.05 0 -0.05" rpy="0 0 0"/>
      <geometry><box size="0.3 0.6 0.45"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="36.4"/>
      <inertia ixx="2.77" ixy="0" ixz="0" iyy="2.51" iyz="0" izz="0.53"/>
    </inertial>
  </link>
  <link name="head_pan_link">
    <visual>
      <origin xyz="0.02 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.2 0.25 0.1"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.2 0.25 0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="6.34"/>
      <inertia ixx="0.032" ixy="0" ixz="0" iyy="0.046" iyz="0" izz="0.057"/>
    </inertial>
  </link>
  <link name="head_tilt_link">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.12 0.3 0.12"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.12 0.3 0.12"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="4.48"/>
      <inertia ixx="0.027" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.028"/>
    </inertial>
  </link>
  <link name="head_plate_frame">
  </link>
  <link name="head_mount_link">
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.28 0.04"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.28 0.04"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="head_mount_kinect_ir_link">
  </link>
  <link name="head_mount_kinect_ir_optical_frame">
  </link>
  <link name="head_mount_kinect_rgb_link">
  </link>
  <link name="head_mount_kinect_rgb_optical_frame">
  </link>
  <link name="r_shoulder_pan_link">
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.4"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.4"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="25.8"/>
      <inertia ixx="0.866" ixy="0" ixz="0" iyy="0.874" iyz="0" izz="0.273"/>
    </inertial>
  </link>
  <link name="r_shoulder_lift_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.08" length="0.15"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.08" length="0.15"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2.75"/>
      <inertia ixx="0.021" ixy="0" ixz="0" iyy="0.021" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="r_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="r_upper_arm_link">
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.06" length="0.36"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.06" length="0.36"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="6.01"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.075" iyz="0" izz="0.075"/>
    </inertial>
  </link>
  <link name="r_elbow_flex_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.0035" ixy="0" ixz="0" iyy="0.0044" iyz="0" izz="0.0035"/>
    </inertial>
  </link>
  <link name="r_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="r_forearm_link">
    <visual>
      <origin xyz="0.16 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.28"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.16 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.045" length="0.28"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2.57"/>
      <inertia ixx="0.0036" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.017"/>
    </inertial>
  </link>
  <link name="r_wrist_flex_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.61"/>
      <inertia ixx="0.0007" ixy="0" ixz="0" iyy="0.0007" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <link name="r_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="r_gripper_palm_link">
    <visual>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.08 0.05"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.08 0.05"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="r_gripper_l_finger_link">
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.015 0.02"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.015 0.02"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="r_gripper_r_finger_link">
    <visual>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.015 0.02"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.015 0.02"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="r_gripper_tool_frame">
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.739675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.33" effort="10000" velocity="0.013"/>
    <safety_controller k_velocity="2000000" k_position="100" soft_lower_limit="0.0115" soft_upper_limit="0.325"/>
    <dynamics damping="20000" friction="0"/>
  </joint>
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.01707 0 0.38145" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.857" upper="2.857" effort="6" velocity="6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.068 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.471238" upper="1.39626" effort="100" velocity="5"/>
    <dynamics damping="10" friction="0"/>
  </joint>
  <joint name="head_plate_frame_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_plate_frame"/>
    <origin xyz="0.0232 0 0.0645" rpy="0 0 0"/>
  </joint>
  <joint name="head_mount_joint" type="fixed">
    <parent link="head_plate_frame"/>
    <child link="head_mount_link"/>
    <origin xyz="-0.0135 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="head_mount_kinect_ir_joint" type="fixed">
    <parent link="head_mount_link"/>
    <child link="head_mount_kinect_ir_link"/>
    <origin xyz="-0.0176 0.0125 0.0447" rpy="0 0 0"/>
  </joint>
  <joint name="head_mount_kinect_ir_optical_frame_joint" type="fixed">
    <parent link="head_mount_kinect_ir_link"/>
    <child link="head_mount_kinect_ir_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
  </joint>
  <joint name="head_mount_kinect_rgb_joint" type="fixed">
    <parent link="head_mount_kinect_ir_link"/>
    <child link="head_mount_kinect_rgb_link"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
  </joint>
  <joint name="head_mount_kinect_rgb_optical_frame_joint" type="fixed">
    <parent link="head_mount_kinect_rgb_link"/>
    <child link="head_mount_kinect_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
  </joint>
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2854" upper="0.7146" effort="30" velocity="2.088"/>
    <safety_controller k_velocity="10" k_position="100" soft_lower_limit="-2.1354" soft_upper_limit="0.5646"/>
    <dynamics damping="10" friction="0"/>
  </joint>
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <safety_controller k_velocity="10" k_position="100" soft_lower_limit="-0.3536" soft_upper_limit="1.2963"/>
    <dynamics damping="10" friction="0"/>
  </joint>
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
    <safety_controller k_velocity="2" k_position="100" soft_lower_limit="-3.75" soft_upper_limit="0.65"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0" effort="30" velocity="3.3"/>
    <safety_controller k_velocity="3" k_position="100" soft_lower_limit="-2.1213" soft_upper_limit="-0.15"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <safety_controller k_velocity="1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0" effort="10" velocity="3.078"/>
    <safety_controller k_velocity="4" k_position="20" soft_lower_limit="-2.0" soft_upper_limit="-0.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <safety_controller k_velocity="2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_gripper_l_finger_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_l_finger_link"/>
    <origin xyz="0.135 0.012 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_gripper_r_finger_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_r_finger_link"/>
    <origin xyz="0.135 -0.012 0" rpy="0 0 0"/>
  </joint>
  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
</robot>
