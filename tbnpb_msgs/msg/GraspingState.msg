# The learning node's current implicit grasping state (parametric bias, PB) and the state of
# its online updater. Published latched on /tbnpb/grasping_state.
#
# header.stamp    time `p` last changed (or the node started).
# header.frame_id the model frame (frame of the tips the model predicts).
std_msgs/Header header

# Current parametric bias p, dim(p) values (unitless; the PB space of the loaded model).
float64[] p

# The trained grasping state whose PB p_k is nearest to p, and the Euclidean distance
# ||p - p_k|| in PB space (unitless). Empty label and NaN distance if the model has no PB table.
string nearest_label
float64 nearest_distance

# Samples in the updater's ring buffer now, and its capacity N_max.
uint32 buffered_samples
uint32 buffer_capacity

# True when the updater is enabled and has collected more than N_thre samples, i.e. every new
# sample runs an update.
bool updater_active

# What the updater adapts: "p" (the method: W fixed, p updated by momentum SGD), "W" (the
# baseline: p fixed, weights updated) or "gauss_newton" (W fixed, p fitted to the buffer).
string update_mode

# Number of updates run since the last reset.
uint32 update_count

# Mean tool-tip residual ||h(u_i, p) - x_i|| over the buffered samples [m], with the current
# model and p. NaN when the buffer is empty.
float64 mean_residual

# Mode gauss_newton: the covariance of p from the buffer's fit, sigma^2 (J^T J)^-1 (J = dh/dp
# over the buffered samples, sigma^2 the residual variance per tip coordinate), dim(p) x dim(p)
# row-major (unitless^2). Empty in the other modes and before the first fit; Inf where the fit
# does not determine p.
float64[] p_covariance

# Grasp changes the updater detected since the last reset (its change_detection: new samples'
# prediction errors far above the recent ones'); on each, the samples of the old grasp were
# dropped from the buffer.
uint32 grasp_changes

# Samples the updater has collected since the node started (a buffer clear, a detected grasp
# change or a reset does not lower it). The node publishes this message on other events too
# (set_parametric_bias, reconfigure, the update service, a model swap): count samples by this.
uint32 samples_collected
