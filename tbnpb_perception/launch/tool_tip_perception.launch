<launch>
  <!-- Tool-tip perception: the head camera's XYZRGB cloud -> the centre of the largest red cluster, published as
       geometry_msgs/PointStamped in target_frame (tf2 at the cloud's stamp). The fused ToolTipDetector does the
       work; the three-nodelet chain (ColorFilter -> EuclideanClustering -> ToolTipCentroid) runs beside it with
       inspect:=true, for rviz, or instead of it with fused:=false. Every nodelet is lazy unless lazy:=false. -->
  <arg name="input" default="/kinect_head/depth_registered/points" doc="PointCloud2 with x, y, z and rgb"/>
  <arg name="output" default="/tool_tip/measured" doc="geometry_msgs/PointStamped of the tip"/>
  <arg name="target_frame" default="base_link"/>
  <arg name="surface_offset" default="0.0"
       doc="[m] publish the tip this far behind the visible surface along the viewing ray (0: the centroid itself)"/>
  <arg name="tf_timeout" default="0.1" doc="[s] of ROS time to wait for the cloud's transform"/>
  <arg name="lazy" default="true" doc="subscribe to the input only while someone listens to an output"/>
  <arg name="manager" default="tool_tip_perception_manager"/>
  <arg name="launch_manager" default="true" doc="false: load into an existing manager named by the manager arg"/>
  <arg name="fused" default="true" doc="the fused ToolTipDetector publishes the output (false: the chain does)"/>
  <arg name="inspect" default="false" doc="also run the chain: /tool_tip/filtered, /tool_tip/cluster, /tool_tip/chain/measured"/>
  <arg name="params" default="$(find tbnpb_perception)/config/tool_tip_perception.yaml"/>
  <arg name="rviz" default="false"/>
  <arg name="chain" value="$(eval arg('inspect') or not arg('fused'))"/>

  <node if="$(arg launch_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <group ns="tool_tip">
    <node if="$(arg fused)" pkg="nodelet" type="nodelet" name="detector" output="screen"
          args="load tbnpb_perception/ToolTipDetector /$(arg manager)">
      <remap from="~input" to="$(arg input)"/>
      <remap from="~output" to="$(arg output)"/>
      <remap from="~marker" to="/tool_tip/marker"/>
      <rosparam command="load" file="$(arg params)"/>
      <param name="target_frame" value="$(arg target_frame)"/>
      <param name="surface_offset" value="$(arg surface_offset)"/>
      <param name="tf_timeout" value="$(arg tf_timeout)"/>
      <param name="lazy" value="$(arg lazy)"/>
    </node>

    <node if="$(arg chain)" pkg="nodelet" type="nodelet" name="color_filter" output="screen"
          args="load tbnpb_perception/ColorFilter /$(arg manager)">
      <remap from="~input" to="$(arg input)"/>
      <remap from="~output" to="/tool_tip/filtered"/>
      <rosparam command="load" file="$(arg params)"/>
      <param name="keep_organized" value="false"/>
      <param name="lazy" value="$(arg lazy)"/>
    </node>
    <node if="$(arg chain)" pkg="nodelet" type="nodelet" name="euclidean_clustering" output="screen"
          args="load tbnpb_perception/EuclideanClustering /$(arg manager)">
      <remap from="~input" to="/tool_tip/filtered"/>
      <remap from="~output" to="/tool_tip/cluster"/>
      <remap from="~cluster_num" to="/tool_tip/cluster_num"/>
      <rosparam command="load" file="$(arg params)"/>
      <param name="lazy" value="$(arg lazy)"/>
    </node>
    <node if="$(arg chain)" pkg="nodelet" type="nodelet" name="centroid" output="screen"
          args="load tbnpb_perception/ToolTipCentroid /$(arg manager)">
      <remap from="~input" to="/tool_tip/cluster"/>
      <remap if="$(arg fused)" from="~output" to="/tool_tip/chain/measured"/>
      <remap unless="$(arg fused)" from="~output" to="$(arg output)"/>
      <remap from="~marker" to="/tool_tip/chain/marker"/>
      <rosparam command="load" file="$(arg params)"/>
      <param name="target_frame" value="$(arg target_frame)"/>
      <param name="surface_offset" value="$(arg surface_offset)"/>
      <param name="tf_timeout" value="$(arg tf_timeout)"/>
      <param name="lazy" value="$(arg lazy)"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="tool_tip_rviz"
        args="-d $(find tbnpb_perception)/rviz/tool_tip_perception.rviz"/>
</launch>
