<?xml version="1.0"?>
<!-- tbnpb's MusashiLarm: the left arm of the tendon-driven musculoskeletal humanoid, as the
     method uses it. A fixed torso (base_link) and head with the Astra S depth camera; three
     shoulder joints and two elbow joints (flexion, forearm rotation) that are commanded
     (dim(u) = 5); a 2-DOF wrist that is not commanded (held by springs in the simulator); the
     hand with l_hand_tool_frame, where the flexible hand holds the tool (x along the stick at
     phi = psi = 0, y the axis phi turns about, z the axis psi turns about).

     Zero posture: the arm hangs straight down. Negative l_shoulder_p / l_elbow_p raise the arm
     and the forearm forward; positive l_shoulder_r lifts the arm out to the left.
     Dimensions (upper arm 0.28 m, forearm 0.26 m, hand 0.07 m) and masses (2.9 kg in all) are
     of an adult-sized arm built from joint modules; plausible, not measured on the robot.
     Every link below the shoulder is an ODE body in tbnpb_sim::MusashiSim; the muscles' routes
     are in tbnpb_sim/src/musashi_muscles.cpp. -->
<robot name="musashi_larm">
  <material name="body"><color rgba="0.82 0.82 0.85 1"/></material>
  <material name="module"><color rgba="0.3 0.32 0.38 1"/></material>
  <material name="black"><color rgba="0.12 0.12 0.12 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="-0.02 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.2 0.34 0.5"/></geometry>
      <material name="body"/>
    </visual>
    <!-- fixed in the world: no inertial (KDL takes none on a root link) -->
  </link>

  <link name="head_link">
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.16 0.14 0.16"/></geometry>
      <material name="body"/>
    </visual>
  </link>
  <joint name="head_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="head_link"/>
    <origin xyz="0 0 0.37" rpy="0 0 0"/>
  </joint>

  <!-- Astra S: 640x480, about 60 x 49.5 deg field of view, 0.4-2 m; looking down (0.5 rad) and
       to the left (0.45 rad) at the duster task (launch_scripts/config/musashi_duster_task.yaml).
       At x ~0.95 m in front it sees from z ~0.39 m (the top edge) down to ~-0.7 m, so the whole
       200 mm cloth stays in view with the tip 250 mm above the task's highest target (where the
       untrained geometric model leaves it); left and right, the task's targets and the stage-2
       data's reference points lie within 22 deg of the axis (half-angle 30). Looking down 0.72
       rad, the top edge was at z ~0.19 m there: the cloth's upper part left the image, and the
       tip perception measured the visible lower part, 60-90 mm below the cloth's centre. -->
  <link name="head_camera_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.16 0.03"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_link"/>
    <child link="head_camera_link"/>
    <origin xyz="0.09 0 0.08" rpy="0 0.5 0.45"/>
  </joint>
  <link name="head_camera_depth_optical_frame"/>
  <joint name="head_camera_depth_optical_joint" type="fixed">
    <parent link="head_camera_link"/>
    <child link="head_camera_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963 0 -1.5707963"/>
  </joint>

  <!-- shoulder: pitch, roll, yaw about one point -->
  <link name="l_shoulder_p_link">
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="module"/>
    </visual>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="l_shoulder_p_joint" type="revolute">
    <parent link="base_link"/>
    <child link="l_shoulder_p_link"/>
    <origin xyz="0 0.22 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="0.8" effort="60" velocity="2.0"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="l_shoulder_r_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="l_shoulder_r_joint" type="revolute">
    <parent link="l_shoulder_p_link"/>
    <child link="l_shoulder_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="1.5" effort="60" velocity="2.0"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="l_upper_arm_link">
    <visual>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.26"/></geometry>
      <material name="body"/>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.12"/>
      <mass value="1.0"/>
      <inertia ixx="0.0069" ixy="0" ixz="0" iyy="0.0069" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <joint name="l_shoulder_y_joint" type="revolute">
    <parent link="l_shoulder_r_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="40" velocity="2.0"/>
    <dynamics damping="0.05"/>
  </joint>

  <!-- elbow: flexion, then forearm rotation 6 cm further down -->
  <link name="l_elbow_link">
    <visual>
      <origin xyz="0 0 -0.03" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.035" length="0.08"/></geometry>
      <material name="module"/>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.03"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="l_elbow_p_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_link"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0.0" effort="40" velocity="2.0"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="l_forearm_link">
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.18"/></geometry>
      <material name="body"/>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.09"/>
      <mass value="0.7"/>
      <inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="l_elbow_y_joint" type="revolute">
    <parent link="l_elbow_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="3.0"/>
    <dynamics damping="0.02"/>
  </joint>

  <!-- wrist: roll and pitch, not commanded -->
  <link name="l_wrist_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/>
    </inertial>
  </link>
  <joint name="l_wrist_r_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_link"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="10" velocity="3.0"/>
    <dynamics damping="0.02"/>
  </joint>

  <link name="l_hand_link">
    <visual>
      <origin xyz="0 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.08 0.04 0.09"/></geometry>
      <material name="module"/>
    </visual>
    <inertial>
      <origin xyz="0 0 -0.045"/>
      <mass value="0.3"/>
      <inertia ixx="0.00029" ixy="0" ixz="0" iyy="0.00041" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="l_wrist_p_joint" type="revolute">
    <parent link="l_wrist_link"/>
    <child link="l_hand_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="3.0"/>
    <dynamics damping="0.02"/>
  </joint>

  <link name="l_hand_tool_frame"/>
  <joint name="l_hand_tool_frame_joint" type="fixed">
    <parent link="l_hand_link"/>
    <child link="l_hand_tool_frame"/>
    <origin xyz="0 0 -0.07" rpy="0 1.5707963 0"/>
  </joint>
</robot>
