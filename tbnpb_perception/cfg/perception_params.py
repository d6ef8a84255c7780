"""The dynamic_reconfigure parameters shared by the perception nodelets' .cfg files (one definition each)."""
from dynamic_reconfigure.parameter_generator_catkin import bool_t, double_t, int_t


def add_filter_params(gen):
    g = gen.add_group('colour_filter')
    g.add('h_min', double_t, 0, 'hue lower bound [deg]; h_min > h_max selects the range that wraps through 0 '
          '(red: 340 .. 20)', 340.0, 0.0, 360.0)
    g.add('h_max', double_t, 0, 'hue upper bound [deg]', 20.0, 0.0, 360.0)
    g.add('s_min', double_t, 0, 'saturation lower bound (HSV, 0..1)', 0.5, 0.0, 1.0)
    g.add('s_max', double_t, 0, 'saturation upper bound (HSV, 0..1)', 1.0, 0.0, 1.0)
    g.add('v_min', double_t, 0, 'value (brightness) lower bound (HSV, 0..1)', 0.4, 0.0, 1.0)
    g.add('v_max', double_t, 0, 'value (brightness) upper bound (HSV, 0..1)', 1.0, 0.0, 1.0)
    r = gen.add_group('region')
    r.add('crop_enabled', bool_t, 0, 'keep only points inside the crop box (cloud frame)', False)
    for axis, lo, hi in (('x', -1.0, 1.0), ('y', -1.0, 1.0), ('z', 0.0, 3.0)):
        r.add('crop_min_' + axis, double_t, 0, 'crop box lower %s in the cloud frame [m]' % axis, lo, -10.0, 10.0)
        r.add('crop_max_' + axis, double_t, 0, 'crop box upper %s in the cloud frame [m]' % axis, hi, -10.0, 10.0)
    r.add('min_range', double_t, 0, 'drop points closer than this to the sensor [m]', 0.0, 0.0, 20.0)
    r.add('max_range', double_t, 0, 'drop points farther than this from the sensor [m]', 5.0, 0.0, 20.0)
    r.add('voxel_leaf', double_t, 0, 'voxel-grid leaf size applied after the filter [m]; 0 disables it',
          0.0, 0.0, 0.1)


def add_cluster_params(gen):
    g = gen.add_group('clustering')
    g.add('cluster_tolerance', double_t, 0, 'margin length of each clustering: points closer than this join one '
          'cluster [m]', 0.02, 0.001, 0.5)
    g.add('min_cluster_size', int_t, 0, 'clusters with fewer points are dropped', 30, 1, 1000000)
    g.add('max_cluster_size', int_t, 0, 'clusters with more points are dropped', 100000, 1, 10000000)
