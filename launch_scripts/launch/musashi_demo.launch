<launch>
  <!-- The MusashiLarm demo (what launch_scripts/demo runs for the robot musashi): the musculoskeletal arm dusting
       with the whole tbnpb graph (musashi_graph.launch: the simulator with its muscles on LCM,
       perception on the Astra S cloud, learning, control), driven by the duster task of
       config/musashi_duster_task.yaml. The arm holds the duster in a free grasp none of the
       models was trained on (grasp1 of free_grasp_seed 101, as in the musashi_duster
       experiment); p starts at the centre of the stage-2 PB table and adapts online. The recorder
       pushes the tool partway (the profile's push: 15 N down at the stick for 0.2 s moves the
       grasp in the hand of springs), writes results_dir and ends the launch. -->
  <arg name="rviz" default="false" doc="open rviz with launch_scripts/rviz/musashi_demo.rviz"/>
  <arg name="model_path" default="" doc="the TBNPB model (required; launch_scripts/demo passes models/musashi_stage2.tbnpb for the robot musashi)"/>
  <arg name="duration" default="150.0" doc="seconds to record before the demo ends"/>
  <arg name="push_at" default="70.0" doc="when the tool is pushed [s]; negative: never"/>
  <arg name="results_dir" default="$(optenv TBNPB_RESULTS /tmp/tbnpb_results)/demo_musashi" doc="where the outputs are written"/>
  <arg name="grasp_name" default="grasp1"/>
  <arg name="free_grasp_seed" default="101" doc="not the stage-2 data's (1): a grasp the model has not seen"/>
  <arg name="initial_label" default="" doc="trained state p starts at (empty: the centre of the PB table)"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="lock_step" default="false"
       doc="on simulated time, at most real time, that waits for the nodes to process each muscle state, joint state and frame (the demo's rostest: its counts then do not depend on the machine's load)"/>

  <include file="$(find launch_scripts)/launch/musashi_graph.launch">
    <arg name="model_path" value="$(arg model_path)"/>
    <arg name="initial_label" value="$(arg initial_label)"/>
    <arg name="grasp_name" value="$(arg grasp_name)"/>
    <arg name="free_grasp_seed" value="$(arg free_grasp_seed)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="use_sim_time" value="$(arg lock_step)"/>
    <arg name="lock_step" value="$(arg lock_step)"/>
  </include>
  <!-- the profile's push (15 N down for 0.2 s); the PB panel to the arm's right, facing the view
       of musashi_demo.rviz -->
  <include file="$(find launch_scripts)/launch/demo_task.launch">
    <arg name="task" value="musashi_duster_task.yaml"/>
    <arg name="joints" value="[l_shoulder_p_joint, l_shoulder_r_joint, l_shoulder_y_joint, l_elbow_p_joint, l_elbow_y_joint]"/>
    <arg name="robot" value="the simulated MusashiLarm"/>
    <arg name="simulator" value="/musashi_sim"/>
    <arg name="push_force" value="[0.0, 0.0, -15.0]"/>
    <arg name="push_frame" value="base_link"/>
    <arg name="push_duration" value="0.2"/>
    <arg name="duration" value="$(arg duration)"/>
    <arg name="push_at" value="$(arg push_at)"/>
    <arg name="results_dir" value="$(arg results_dir)"/>
    <arg name="panel_origin" value="[0.4, -0.45, 0.15]"/>
    <arg name="panel_yaw" value="0.6"/>
    <arg name="panel_size" value="0.4"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="musashi_demo.rviz"/>
  </include>
</launch>
