// Datasets as rosbags of tbnpb_msgs/ToolTipSample (the ROS side of dataset I/O).
#pragma once

#include <string>
#include <vector>

#include "tbnpb_core/dataset.h"

namespace tbnpb {

// Reads every tbnpb_msgs/ToolTipSample of a bag (any topic, or only `topic` when given).
// Bad messages (u size differs from the first or from joint_names, NaN/Inf, empty label,
// frames that differ) are reported with their index, topic and stamp; throws DatasetError.
Dataset readBag(const std::string& path, const std::string& topic = "");

// Writes a dataset as a bag on `topic`, atomically (temporary file + rename).
void writeBag(const Dataset& data, const std::string& path, const std::string& topic = "/tbnpb/samples");

// Reads a CSV or a bag by its extension (.csv / .bag).
Dataset readDataset(const std::string& path);

}  // namespace tbnpb
