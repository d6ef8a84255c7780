#include "tbnpb_learning/tip_markers.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>

namespace tbnpb {

visualization_msgs::MarkerArray tipMarkers(const std::string& frame_id, const VectorD& estimated,
                                           const MatrixD& tip_cov, const VectorD* measured) {
  visualization_msgs::MarkerArray arr;
  auto sphere = [&](int id, const VectorD& x, float r, float g, float b) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame_id;
    m.header.stamp = ros::Time();
    m.ns = "tbnpb_tool_tip";
    m.id = id;
    m.type = visualization_msgs::Marker::SPHERE;
    m.pose.position.x = x[0];
    m.pose.position.y = x[1];
    m.pose.position.z = x[2];
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 0.04;
    m.color.r = r;
    m.color.g = g;
    m.color.b = b;
    m.color.a = 0.9f;
    return m;
  };
  arr.markers.push_back(sphere(0, estimated, 0.1f, 0.8f, 0.2f));  // estimated: green
  if (measured) {
    arr.markers.push_back(sphere(1, *measured, 0.9f, 0.2f, 0.1f));  // measured: red
    visualization_msgs::Marker line = sphere(2, estimated, 1.0f, 1.0f, 0.2f);
    line.type = visualization_msgs::Marker::LINE_LIST;  // the residual
    line.pose.position.x = line.pose.position.y = line.pose.position.z = 0;
    line.scale.x = 0.006;
    geometry_msgs::Point a, b;
    a.x = estimated[0];
    a.y = estimated[1];
    a.z = estimated[2];
    b.x = (*measured)[0];
    b.y = (*measured)[1];
    b.z = (*measured)[2];
    line.points = {a, b};
    arr.markers.push_back(line);
  }
  // the confidence of the estimate: the 2-sigma ellipsoid of J_p Sigma_p J_p^T around it
  // (translucent green; removed when the updater gives no covariance)
  visualization_msgs::Marker ell = sphere(3, estimated, 0.1f, 0.8f, 0.2f);
  ell.color.a = 0.3f;
  if (tip_cov.rows() == 3 && tip_cov.cols() == 3) {
    const Eigen::Matrix3d c3 = tip_cov;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c3);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a rotation
    const Eigen::Quaterniond q(axes);
    ell.pose.orientation.x = q.x();
    ell.pose.orientation.y = q.y();
    ell.pose.orientation.z = q.z();
    ell.pose.orientation.w = q.w();
    const Eigen::Vector3d sd = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    // diameters of 2 sigma each way; at least 2 mm so that rviz draws it
    ell.scale.x = std::max(4.0 * sd[0], 0.002);
    ell.scale.y = std::max(4.0 * sd[1], 0.002);
    ell.scale.z = std::max(4.0 * sd[2], 0.002);
  } else {
    ell.action = visualization_msgs::Marker::DELETE;
  }
  arr.markers.push_back(ell);
  return arr;
}

}  // namespace tbnpb
