# The MusashiLarm's muscles as its low level reports them (musashi_bridge republishes each
# tbnpb_lcm.muscle_state_t on /musashi/muscle_states).
#
# header.stamp    time of the measurement (the LCM message's utime).
std_msgs/Header header

# One entry per muscle, in the same order in every field.
string[] name
# Measured muscle (wire) length [m]: the length the motor has wound its wire to.
float64[] length
# Measured tension [N] (>= 0: a muscle only pulls).
float64[] tension
# The length last commanded [m] (NaN until the bridge has sent a command).
float64[] commanded_length
