# Thresholds of the tool-tip perception nodelets (each reads the keys it knows; all are dynamic_reconfigure
# parameters, see cfg/perception_params.py for their meaning and bounds). The tip is red: hue 340..20 deg wraps
# through 0.
h_min: 340.0
h_max: 20.0
s_min: 0.5
s_max: 1.0
v_min: 0.4
v_max: 1.0
crop_enabled: false
min_range: 0.0
max_range: 5.0
voxel_leaf: 0.0
cluster_tolerance: 0.02
min_cluster_size: 30
max_cluster_size: 100000
tf_timeout: 0.1
