// The learning node's rviz markers (~markers): the estimated tip (green, id 0), the last measured
// tip (red, 1) and the residual between them (yellow line, 2), and the estimate's confidence, the
// 2-sigma ellipsoid of its covariance (translucent green, 3; DELETE when there is none).
#pragma once

#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "tbnpb_core/types.h"

namespace tbnpb {

// `tip_cov`: the estimate's 3 x 3 covariance [m^2] (any other size: none); `measured` may be null.
visualization_msgs::MarkerArray tipMarkers(const std::string& frame_id, const VectorD& estimated,
                                           const MatrixD& tip_cov, const VectorD* measured);

}  // namespace tbnpb
