<launch>
  <!-- The graph the rostests run: a static head-camera transform, synthetic frames from the camera and
       tool_tip_perception.launch on them (fused detector and, with inspect, the three-nodelet chain). -->
  <arg name="rate" default="10.0"/>
  <arg name="inspect" default="true"/>
  <arg name="lazy" default="true"/>
  <node pkg="tbnpb_perception" type="static_transform.py" name="head_camera_tf">
    <param name="parent" value="base_link"/>
    <param name="child" value="head_mount_kinect_rgb_optical_frame"/>
    <param name="x" value="0.1"/>
    <param name="y" value="0.02"/>
    <param name="z" value="1.3"/>
    <param name="roll" value="-1.97"/>
    <param name="pitch" value="0.0"/>
    <param name="yaw" value="-1.5708"/>
  </node>
  <node pkg="tbnpb_perception" type="synthetic_cloud_publisher" name="camera" output="screen">
    <param name="rate" value="$(arg rate)"/>
    <param name="width" value="320"/>
    <param name="height" value="240"/>
  </node>
  <include file="$(find tbnpb_perception)/launch/tool_tip_perception.launch">
    <arg name="input" value="/camera/points"/>
    <arg name="inspect" value="$(arg inspect)"/>
    <arg name="lazy" value="$(arg lazy)"/>
  </include>
</launch>
