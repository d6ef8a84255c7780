<launch>
  <!-- Training data on the MusashiLarm (see launch_scripts/train_models - -robot musashi).
       Stage 1 (simulator:=geometric, the paper's geometric simulator): the kinematic arm from the
       URDF through KDL with a rigid stick (musashi_geometric_sim), the nine states l500 x phi
       {0, 30, 60} x psi {-30, 0, 30}, the tip from the model, postures by the same seeded walk as
       the PR2's stage 1. -->
  <arg name="out_csv" default="" doc="samples go here (resumed if it exists; required)"/>
  <arg name="out_bag" default="" doc="and here once complete (tbnpb_msgs/ToolTipSample on /tbnpb/samples)"/>
  <arg name="states" default="musashi" doc="grasp labels, comma separated, or musashi (the nine)"/>
  <arg name="samples_per_state" default="1000"/>
  <arg name="spread" default="0.6" doc="[rad] half width of the posture box around the working posture (walk)"/>
  <arg name="seed" default="1"/>

  <include file="$(find tbnpb_sim)/launch/musashi_model.launch"/>
  <node pkg="tbnpb_sim" type="musashi_geometric_sim" name="musashi_geometric_sim" required="true">
    <rosparam file="$(find tbnpb_sim)/config/musashi_sim.yaml" command="load"/>
    <remap from="joint_states" to="/musashi/joint_states"/>
  </node>
  <node pkg="launch_scripts" type="collect_data" name="collect_data" required="true" output="screen">
    <param name="simulator" value="/musashi_geometric_sim"/>
    <rosparam param="joints">[l_shoulder_p_joint, l_shoulder_r_joint, l_shoulder_y_joint, l_elbow_p_joint, l_elbow_y_joint]</rosparam>
    <param name="postures" value="walk"/>
    <param name="source" value="ground_truth"/>
    <param name="out_csv" value="$(arg out_csv)"/>
    <param name="out_bag" value="$(arg out_bag)"/>
    <param name="states" value="$(arg states)"/>
    <param name="samples_per_state" value="$(arg samples_per_state)"/>
    <param name="spread" value="$(arg spread)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="settle" value="0.0"/>
  </node>
</launch>
