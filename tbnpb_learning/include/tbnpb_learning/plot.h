// PNG figures of training: the loss curve and the PB table (PCA to 2-D). OpenCV, no ROS.
#pragma once

#include <string>
#include <vector>

#include "tbnpb_core/model.h"
#include "tbnpb_core/trainer.h"

namespace tbnpb {

// Mean tip error per epoch (training, and validation when present) on a log scale [mm].
void plotLossCurve(const std::vector<EpochReport>& curve, const std::string& path);
// The PB table projected on its first two principal components, one labelled point per state.
void plotPbTable(const PbTable& pb, const std::string& path);

}  // namespace tbnpb
