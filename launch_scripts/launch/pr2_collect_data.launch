<launch>
  <!-- Training data on the simulated PR2, as fast as the simulation runs (simulated time).
       Stage 1 (the paper's simulator): the tip at rest from the simulator, the nine grasping
       states, 1000 samples each. Stage 2 (the "real robot"): profile:=real, the tip through
       perception, fewer samples from the duster motion (postures:=task, planned by the controller
       with the stage-1 model; see launch_scripts/train_models).

       On a robot (interface:=robot: a real PR2's bringup, or tbnpb_sim's pr2_sim.launch
       interface:=robot, already running): no simulator is started or used; perception, the
       learning node and the controller (planning with plan_model_path) start here, and
       collect_data asks a person to set each grasp (its prompt in this terminal; answer with
         rosservice call /collect_data/grasp_set
       or run collect_data with rosrun to answer with Enter), moves the arm through
       /r_arm_controller/command and records each posture once the arm and the cloth are at rest
       (launch_scripts/scripts/collect_data). Ctrl-C stops the arm; the same command resumes. -->
  <arg name="interface" default="simulator" doc="simulator, or robot: only what a real PR2 offers (then source:=perception, postures:=task)"/>
  <arg name="robot" value="$(eval interface == 'robot')"/>
  <arg name="out_csv" default="" doc="samples go here (resumed if it exists; required)"/>
  <arg name="out_bag" default="" doc="and here once complete (tbnpb_msgs/ToolTipSample on /tbnpb/samples)"/>
  <arg name="states" default="paper" doc="grasp labels, comma separated, or paper (the nine)"/>
  <arg name="samples_per_state" default="1000"/>
  <arg name="source" default="$(eval 'perception' if interface == 'robot' else 'ground_truth')" doc="ground_truth or perception"/>
  <arg name="profile" default="sim" doc="sim or real (tbnpb_sim/config/real_profile.yaml)"/>
  <arg name="tool_type" default="normal"/>
  <arg name="postures" default="$(eval 'task' if interface == 'robot' else 'walk')" doc="walk (random joint angles) or task (the duster motion, planned)"/>
  <arg name="spread" default="0.6" doc="[rad] half width of the posture box around the working posture (walk)"/>
  <arg name="plan_model_path" default="" doc="postures:=task: the model the controller plans with (stage 1)"/>
  <arg name="references" default="3" doc="postures:=task: reference points of the duster motion per state"/>
  <arg name="reference_spread" default="0.1" doc="[m] postures:=task: the other reference points lie within this of the task's"/>
  <arg name="seed" default="1"/>
  <arg name="settle" default="1.2" doc="[s] of simulated time after each move"/>
  <!-- moves run as fast as they can (move_and_settle); between them the simulator runs at this
       rate: with perception, slow enough for tf to keep up with the camera -->
  <arg name="real_time_factor" default="$(eval 2.0 if source == 'perception' else 0.0)"/>

  <arg name="working_posture" default="$(find launch_scripts)/config/pr2_working_posture.yaml"
       doc="interface:=robot: the arm's working posture and where the torso and the head must stand"/>

  <include unless="$(arg robot)" file="$(find tbnpb_sim)/launch/pr2_sim.launch">
    <arg name="use_sim_time" value="true"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="clock_rate" value="100"/>
    <arg name="profile" value="$(arg profile)"/>
    <arg name="tool_type" value="$(arg tool_type)"/>
    <arg name="seed" value="$(arg seed)"/>
    <!-- the method's data-collection rate: a frame per sample is enough -->
    <arg name="camera_rate" value="5"/>
  </include>
  <include if="$(eval source == 'perception')" file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
    <arg name="surface_offset" value="0.0167"/>
    <!-- right after a move the transforms of its burst of joint states may still be on their way -->
    <arg name="tf_timeout" value="$(eval 0.1 if robot else 0.5)"/>
  </include>
  <group if="$(eval postures == 'task')">
    <!-- the planner's p is the label's (collect_data sets it for each state) and stays there: an
         updater fed by the perceived tips would move it by how they come (their rate and stamps
         differ between the simulator and a robot), and the postures with it -->
    <include file="$(find tbnpb_learning)/launch/learning.launch">
      <arg name="model_path" value="$(arg plan_model_path)"/>
      <arg name="update" value="false"/>
    </include>
    <include file="$(find tbnpb_control)/launch/tool_tip_controller.launch">
      <arg name="model_path" value="$(arg plan_model_path)"/>
      <arg name="refine" value="true"/>
      <arg name="iterations" value="30"/>
    </include>
  </group>
  <node pkg="launch_scripts" type="collect_data" name="collect_data" required="true" output="screen">
    <param name="interface" value="$(arg interface)"/>
    <rosparam if="$(arg robot)" ns="working_posture" file="$(arg working_posture)" command="load"/>
    <param name="postures" value="$(arg postures)"/>
    <rosparam if="$(eval postures == 'task')" ns="task" file="$(find launch_scripts)/config/pr2_duster_task.yaml" command="load"/>
    <param name="references" value="$(arg references)"/>
    <param name="reference_spread" value="$(arg reference_spread)"/>
    <param name="out_csv" value="$(arg out_csv)"/>
    <param name="out_bag" value="$(arg out_bag)"/>
    <param name="states" value="$(arg states)"/>
    <param name="samples_per_state" value="$(arg samples_per_state)"/>
    <param name="source" value="$(arg source)"/>
    <param name="tool_type" value="$(arg tool_type)"/>
    <param name="spread" value="$(arg spread)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="settle" value="$(arg settle)"/>
  </node>
</launch>
