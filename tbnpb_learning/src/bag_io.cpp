#include "tbnpb_learning/bag_io.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tbnpb_msgs/ToolTipSample.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace tbnpb {

Dataset readBag(const std::string& path, const std::string& topic) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw DatasetError("cannot read bag " + path + ": " + e.what());
  }
  Dataset data;
  BadEntries bad("message");
  int index = 0;
  try {
    rosbag::View view = topic.empty() ? rosbag::View(bag, rosbag::TypeQuery("tbnpb_msgs/ToolTipSample"))
                                      : rosbag::View(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      ++index;
      const tbnpb_msgs::ToolTipSample::ConstPtr s = m.instantiate<tbnpb_msgs::ToolTipSample>();
      std::string why;
      if (!s) {
        why = "is a " + m.getDataType() + ", not tbnpb_msgs/ToolTipSample";
      } else if (s->u.empty()) {
        why = "has an empty u";
      } else if (data.size() > 0 && static_cast<int>(s->u.size()) != data.dimU()) {
        why = "has " + std::to_string(s->u.size()) + " joint values, earlier samples " + std::to_string(data.dimU());
      } else if (!s->joint_names.empty() && s->joint_names.size() != s->u.size()) {
        why = "has " + std::to_string(s->joint_names.size()) + " joint names for " + std::to_string(s->u.size()) +
              " values";
      } else if (s->grasp_label.empty()) {
        why = "has an empty grasp_label (training needs the state each sample was collected under)";
      } else if (!data.frame_id.empty() && s->header.frame_id != data.frame_id) {
        why = "is in frame '" + s->header.frame_id + "', earlier samples in '" + data.frame_id + "'";
      } else {
        Eigen::Map<const VectorD> u(s->u.data(), static_cast<Eigen::Index>(s->u.size()));
        VectorD x(3);
        x << s->tip.x, s->tip.y, s->tip.z;
        if (!u.allFinite() || !x.allFinite()) {
          why = "contains NaN or Inf";
        } else {
          data.add(s->grasp_label, u, x);
          if (data.joint_names.empty()) data.joint_names = s->joint_names;
          if (data.frame_id.empty()) data.frame_id = s->header.frame_id;
        }
      }
      if (!why.empty()) {
        char stamp[64];
        std::snprintf(stamp, sizeof(stamp), "%.3f", m.getTime().toSec());
        bad.add("message " + std::to_string(index) + " on " + m.getTopic() + " at " + stamp, why);
      }
    }
  } catch (const rosbag::BagException& e) {
    throw DatasetError("cannot read bag " + path + ": " + e.what());
  }
  bad.raiseIfAny(path);
  if (data.size() == 0) throw DatasetError(path + " holds no tbnpb_msgs/ToolTipSample messages");
  return data;
}

void writeBag(const Dataset& data, const std::string& path, const std::string& topic) {
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  try {
    rosbag::Bag bag(tmp, rosbag::bagmode::Write);
    ros::Time t(1.0);
    for (int i = 0; i < data.size(); ++i) {
      tbnpb_msgs::ToolTipSample s;
      s.header.seq = static_cast<uint32_t>(i);
      s.header.stamp = t;
      s.header.frame_id = data.frame_id;
      s.joint_names = data.joint_names;
      s.u.assign(data.U.col(i).data(), data.U.col(i).data() + data.dimU());
      s.tip.x = data.X(0, i);
      s.tip.y = data.X(1, i);
      s.tip.z = data.X(2, i);
      s.grasp_label = data.labels[static_cast<size_t>(data.state[static_cast<size_t>(i)])];
      bag.write(topic, t, s);
      t += ros::Duration(0.2);
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write bag " + path + ": " + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

Dataset readDataset(const std::string& path) {
  auto ends = [&](const std::string& ext) {
    return path.size() >= ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (ends(".bag")) return readBag(path);
  if (ends(".csv")) return readCsv(path);
  throw DatasetError(path + ": unknown dataset type (expected .csv or .bag)");
}

}  // namespace tbnpb
