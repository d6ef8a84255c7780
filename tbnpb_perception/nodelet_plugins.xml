<library path="lib/libtbnpb_perception_nodelets">
  <class name="tbnpb_perception/ColorFilter" type="tbnpb_perception::ColorFilterNodelet" base_class_type="nodelet::Nodelet">
    <description>HSV colour filter with hue wrap-around, crop box, range limits and voxel grid: ~input PointCloud2 (XYZRGB) -> ~output PointCloud2.</description>
  </class>
  <class name="tbnpb_perception/EuclideanClustering" type="tbnpb_perception::EuclideanClusteringNodelet" base_class_type="nodelet::Nodelet">
    <description>Euclidean clustering: ~input PointCloud2 -> ~output PointCloud2 (the largest cluster) and ~cluster_num std_msgs/Int32.</description>
  </class>
  <class name="tbnpb_perception/ToolTipCentroid" type="tbnpb_perception::ToolTipCentroidNodelet" base_class_type="nodelet::Nodelet">
    <description>Centroid of a cluster cloud in a target frame (tf2): ~input PointCloud2 -> ~output geometry_msgs/PointStamped, ~marker.</description>
  </class>
  <class name="tbnpb_perception/ToolTipDetector" type="tbnpb_perception::ToolTipDetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>The fused chain (filter, clustering, centroid) in one callback: ~input PointCloud2 (XYZRGB) -> ~output geometry_msgs/PointStamped in a target frame, ~marker, ~cluster_num.</description>
  </class>
</library>
