<launch>
  <!-- Training data on the MusashiLarm (see launch_scripts/train_models - -robot musashi).
       Stage 1 (simulator:=geometric, the paper's geometric simulator): the kinematic arm from the
       URDF through KDL with a rigid stick (musashi_geometric_sim), the nine states l500 x phi
       {0, 30, 60} x psi {-30, 0, 30}, the tip from the model, postures by the same seeded walk as
       the PR2's stage 1.
       Stage 2 (simulator:=musculoskeletal, the paper's "actual robot"): the musculoskeletal arm
       (musashi.launch: musashi_sim, the conversion service, the bridge), its four free grasps,
       the tip through perception on the Astra S cloud, the postures of the duster motion at
       ~references reference points, each target planned by the controller with the stage-1
       model (plan_model_path). -->
  <arg name="out_csv" default="" doc="samples go here (resumed if it exists; required)"/>
  <arg name="out_bag" default="" doc="and here once complete (tbnpb_msgs/ToolTipSample on /tbnpb/samples)"/>
  <arg name="states" default="musashi" doc="grasp labels, comma separated, musashi (the nine), free (grasp1..grasp4)"/>
  <arg name="samples_per_state" default="1000"/>
  <arg name="spread" default="0.6" doc="[rad] half width of the posture box around the working posture (walk)"/>
  <arg name="seed" default="1"/>
  <arg name="simulator" default="geometric" doc="geometric (stage 1) or musculoskeletal (stage 2)"/>
  <arg name="plan_model_path" default="" doc="musculoskeletal: the model the controller plans with (stage 1)"/>
  <arg name="references" default="3" doc="musculoskeletal: reference points of the duster motion per state"/>
  <arg name="reference_spread" default="0.1" doc="[m] musculoskeletal: the other reference points lie within this of the task's"/>
  <arg name="settle" default="1.5" doc="[s] musculoskeletal: simulated time after each move (the muscles' motors pace it)"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="urdf" default="$(find tbnpb_description)/urdf/musashi_larm.urdf" doc="the arm's URDF (its kinematics, its camera)"/>
  <arg name="task" default="$(find launch_scripts)/config/musashi_duster_task.yaml"
       doc="musculoskeletal: the duster task's geometry (train_models passes it, so its recipe notices a change)"/>
  <arg name="geometric" value="$(eval simulator == 'geometric')"/>

  <group if="$(arg geometric)">
    <include file="$(find tbnpb_description)/launch/musashi_model.launch">
      <arg name="urdf" value="$(arg urdf)"/>
    </include>
    <node pkg="tbnpb_sim" type="musashi_geometric_sim" name="musashi_geometric_sim" required="true">
      <rosparam file="$(find tbnpb_sim)/config/musashi_sim.yaml" command="load"/>
      <remap from="joint_states" to="/musashi/joint_states"/>
    </node>
  </group>
  <group unless="$(arg geometric)">
    <!-- moves run as fast as they can (move_and_settle); between them at twice real time, slow
         enough for tf to keep up with the camera -->
    <include file="$(find tbnpb_sim)/launch/musashi.launch">
      <arg name="urdf" value="$(arg urdf)"/>
      <arg name="use_sim_time" value="true"/>
      <arg name="real_time_factor" value="2.0"/>
      <arg name="camera_rate" value="5"/>
      <arg name="lcm_url" value="$(arg lcm_url)"/>
    </include>
    <include file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
      <arg name="input" value="/head_camera/depth_registered/points"/>
      <arg name="surface_offset" value="0.0167"/>
      <arg name="tf_timeout" value="0.5"/>
    </include>
    <include file="$(find tbnpb_learning)/launch/learning.launch">
      <arg name="model_path" value="$(arg plan_model_path)"/>
      <arg name="command_source" value="command"/>
      <arg name="command" value="/musashi/command"/>
      <arg name="joint_states" value="/musashi/joint_states"/>
    </include>
    <!-- plans only (collect_data asks with execute false) -->
    <include file="$(find tbnpb_control)/launch/tool_tip_controller.launch">
      <arg name="model_path" value="$(arg plan_model_path)"/>
      <arg name="command" value="/musashi/command"/>
      <arg name="joint_states" value="/musashi/joint_states"/>
      <arg name="tool_frame" value="l_hand_tool_frame"/>
      <arg name="refine" value="true"/>
      <arg name="iterations" value="30"/>
      <!-- the MusashiLarm's tip box and head camera (musashi_graph.launch) -->
      <arg name="workspace_min" value="[0.4, -0.3, -0.7]"/>
      <arg name="workspace_max" value="[1.4, 0.9, 0.5]"/>
      <arg name="keep_out_frame" value="head_camera_link"/>
    </include>
  </group>
  <node pkg="launch_scripts" type="collect_data" name="collect_data" required="true" output="screen">
    <param name="simulator" value="$(eval '/musashi_geometric_sim' if simulator == 'geometric' else '/musashi_sim')"/>
    <rosparam param="joints">[l_shoulder_p_joint, l_shoulder_r_joint, l_shoulder_y_joint, l_elbow_p_joint, l_elbow_y_joint]</rosparam>
    <param name="postures" value="$(eval 'walk' if simulator == 'geometric' else 'task')"/>
    <param name="source" value="$(eval 'ground_truth' if simulator == 'geometric' else 'perception')"/>
    <rosparam unless="$(arg geometric)" ns="task" file="$(arg task)" command="load"/>
    <param name="references" value="$(arg references)"/>
    <param name="reference_spread" value="$(arg reference_spread)"/>
    <param name="out_csv" value="$(arg out_csv)"/>
    <param name="out_bag" value="$(arg out_bag)"/>
    <param name="states" value="$(arg states)"/>
    <param name="samples_per_state" value="$(arg samples_per_state)"/>
    <param name="spread" value="$(arg spread)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="settle" value="$(eval 0.0 if simulator == 'geometric' else settle)"/>
  </node>
</launch>
