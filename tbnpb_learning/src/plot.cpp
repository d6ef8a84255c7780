#include "tbnpb_learning/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tbnpb_core/pca.h"

namespace tbnpb {
namespace {

const cv::Scalar kBlack(30, 30, 30), kGrey(200, 200, 200), kBlue(180, 110, 30), kOrange(20, 130, 240);
constexpr int kW = 800, kH = 500, kLeft = 80, kRight = 30, kTop = 40, kBottom = 60;

struct Axes {
  double x0, x1, y0, y1;
  bool log_y;
  cv::Point map(double x, double y) const {
    const double fy =
        log_y ? (std::log10(y) - std::log10(y0)) / (std::log10(y1) - std::log10(y0)) : (y - y0) / (y1 - y0);
    const double fx = (x - x0) / (x1 - x0);
    return {kLeft + static_cast<int>(fx * (kW - kLeft - kRight)),
            kH - kBottom - static_cast<int>(fy * (kH - kTop - kBottom))};
  }
};

void text(cv::Mat& img, const std::string& s, cv::Point p, double scale = 0.45, const cv::Scalar& c = kBlack) {
  cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

void frame(cv::Mat& img, const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  cv::rectangle(img, {kLeft, kTop}, {kW - kRight, kH - kBottom}, kBlack, 1);
  text(img, title, {kW / 2 - 180, 22}, 0.55);
  text(img, xlabel, {kW / 2 - 20, kH - 15});
  text(img, ylabel, {8, kTop - 8});
}

void save(const cv::Mat& img, const std::string& path) {
  // atomically, like every output: write a temporary PNG and rename it
  const std::string tmp = path + ".tmp.png";
  if (!cv::imwrite(tmp, img)) throw std::runtime_error("cannot write " + path);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

std::string fmt(const char* f, double v) {
  char b[32];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

}  // namespace

void plotLossCurve(const std::vector<EpochReport>& curve, const std::string& path) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  frame(img, "mean tool-tip error per epoch", "epoch", "error [mm]");
  if (!curve.empty()) {
    double lo = 1e9, hi = 0;
    for (const auto& e : curve) {
      for (double v : {e.train_error, e.validation_error}) {
        if (std::isfinite(v) && v > 0) {
          lo = std::min(lo, v * 1e3);
          hi = std::max(hi, v * 1e3);
        }
      }
    }
    lo = std::pow(10.0, std::floor(std::log10(lo)));
    hi = std::pow(10.0, std::ceil(std::log10(hi)));
    if (hi <= lo) hi = lo * 10;
    const Axes ax{1, std::max(2.0, static_cast<double>(curve.back().epoch)), lo, hi, true};
    for (double d = lo; d <= hi * 1.001; d *= 10) {
      const cv::Point p = ax.map(ax.x0, d);
      cv::line(img, p, {kW - kRight, p.y}, kGrey, 1);
      text(img, fmt("%g", d), {10, p.y + 5});
    }
    for (int i = 0; i <= 4; ++i) {
      const double e = ax.x0 + (ax.x1 - ax.x0) * i / 4;
      text(img, fmt("%.0f", e), {ax.map(e, lo).x - 10, kH - kBottom + 20});
    }
    auto polyline = [&](bool validation, const cv::Scalar& color) {
      std::vector<cv::Point> pts;
      for (const auto& e : curve) {
        const double v = (validation ? e.validation_error : e.train_error) * 1e3;
        if (std::isfinite(v) && v > 0) pts.push_back(ax.map(e.epoch, v));
      }
      if (pts.size() > 1) cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
      return !pts.empty();
    };
    polyline(false, kBlue);
    text(img, "training", {kW - kRight - 150, kTop + 20}, 0.45, kBlue);
    if (polyline(true, kOrange)) text(img, "validation", {kW - kRight - 150, kTop + 40}, 0.45, kOrange);
    text(img, "final " + fmt("%.1f", curve.back().train_error * 1e3) + " mm", {kW - kRight - 150, kTop + 60});
  }
  save(img, path);
}

void plotPbTable(const PbTable& pb, const std::string& path) {
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  frame(img, "parametric bias of the trained grasping states (PCA)", "PC1", "PC2");
  if (pb.size() > 0 && pb.values.rows() > 0) {
    const Pca r = pca(pb.values, 2);
    double x0 = r.projected.row(0).minCoeff(), x1 = r.projected.row(0).maxCoeff();
    double y0 = r.projected.row(1).minCoeff(), y1 = r.projected.row(1).maxCoeff();
    const double span = std::max({x1 - x0, y1 - y0, 1e-6});
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    const Axes ax{cx - 0.6 * span, cx + 0.6 * span, cy - 0.6 * span, cy + 0.6 * span, false};
    for (int k = 0; k < pb.size(); ++k) {
      const cv::Point p = ax.map(r.projected(0, k), r.projected(1, k));
      cv::circle(img, p, 5, kBlue, cv::FILLED, cv::LINE_AA);
      text(img, pb.labels[static_cast<size_t>(k)], {p.x + 8, p.y - 6}, 0.4);
    }
    const double total = r.explained_variance.sum();
    if (total > 0) {
      text(img,
           "explained variance " + fmt("%.0f%%", 100 * r.explained_variance[0] / total) + " / " +
               fmt("%.0f%%", 100 * r.explained_variance[1] / total),
           {kLeft + 10, kH - kBottom - 10});
    }
  }
  save(img, path);
}

}  // namespace tbnpb
