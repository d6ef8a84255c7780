// Colour calibration for a real cloth (no ROS): pick the cloth's points out of a cloud, fit the colour filter's HSV
// bounds to their colours (percentiles with margins; a hue range that wraps through 0 for red), and write the
// fitted bounds into a perception parameter file. `rosrun tbnpb_perception calibrate_color` is the shell.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tbnpb_perception/clustering.h"
#include "tbnpb_perception/color_filter.h"

namespace tbnpb_perception {

/// The colour of point i of a view, by the core's own conversion (rgbToHsv, exactly pcl's).
inline Hsv hsvAt(const CloudView& view, std::size_t i) {
  const std::uint8_t* c = view.point(i) + view.off_rgb;  // b, g, r in memory order
  return rgbToHsv(c[2], c[1], c[0]);
}

/// Whether point i of a view has finite x, y, z.
bool finiteAt(const CloudView& view, std::size_t i);

/// The finite points of the view within `radius` [m] of `centre` (the view's frame), in index order.
std::vector<std::uint32_t> pointsNear(const CloudView& view, const Eigen::Vector3f& centre, float radius);

/// Where to look for the cloth without being told its position: the central window of an organised view.
struct CentreSelection {
  float window = 0.25f;     // the window's width and height, as a fraction of the image's
  float min_depth = 0.3f;   // [m] along the optical axis (z of the camera's optical frame)
  float max_depth = 1.5f;   // [m]
  ClusterParams cluster{};  // clusters of the window's points within the depth range
};

/// Throws std::invalid_argument with a sentence on a window outside (0, 1], a depth range that is empty or not
/// positive, or invalid cluster parameters.
void validate(const CentreSelection& selection);

/// The cluster nearest to the camera (least median depth) among the finite points in the central window of an
/// organised view that lie within the depth range: the thing held up in front of the camera. Indices into the
/// view, in index order; empty when no cluster has at least cluster.min_size points. Throws std::invalid_argument
/// for a view that is not organised.
std::vector<std::uint32_t> centreCluster(const CloudView& view, const CentreSelection& selection);

struct CalibrationParams {
  float low_percentile = 2.f;    // [%] the bounds are these percentiles of the cloth's colours ...
  float high_percentile = 98.f;  // [%]
  float hue_margin = 10.f;       // [deg] ... widened by these margins
  float saturation_margin = 0.1f;
  float value_margin = 0.1f;
  float grey_saturation = 0.15f;  // points less saturated than this have no meaningful hue: not the cloth's
  float hue_window = 20.f;        // [deg] the cloth's colours: the hues within this of the commonest one
  float min_share = 0.4f;         // at least this share of the selected points with a hue must be the cloth's
  std::size_t min_points = 50;    // fewer selected points (or of the cloth's colour) is an error
};

/// Throws std::invalid_argument on percentiles outside [0, 100] or not increasing, negative margins, ...
void validate(const CalibrationParams& params);

struct HsvFit {
  HsvRange range;                // the fitted bounds (h_min > h_max: the range wraps through 0)
  std::size_t points = 0;        // colours given
  std::size_t hue_points = 0;    // of them, saturated enough to carry a hue
  std::size_t cloth_points = 0;  // of those, within hue_window of the commonest hue: the ones fitted
  float hue_centre = 0.f;        // [deg] their circular mean
  float hue_spread = 0.f;        // [deg] high - low percentile, before the margins
  float s_low = 0.f, s_high = 0.f, v_low = 0.f, v_high = 0.f;  // the percentiles, before the margins
  bool wraps() const { return range.h_min > range.h_max; }
};

/// The p-th percentile (0..100) of values, linearly interpolated between the sorted values; NaN when empty.
float percentile(std::vector<float> values, float p);

/// The HSV bounds of a cloth from the colours of the points selected on it. The cloth's colours are those at least
/// grey_saturation saturated whose hue is within hue_window of the commonest hue (the peak of a hue histogram,
/// refined by a circular mean): the grey of a tool's shaft, a wall or another colour in the selection is left out.
/// Saturation and value go between their low and high percentiles over the cloth's colours, widened by the margins
/// (within [0, 1]); the hue between the percentiles of its angle about the centre, widened by hue_margin, so that a
/// red range comes out as e.g. 345 .. 15 (h_min > h_max); a range that would span the whole circle is 0 .. 360.
/// Throws std::invalid_argument with the reason when fewer than min_points colours are given, have a hue or are
/// the cloth's, or when the cloth's are less than min_share of those with a hue (not one colour).
HsvFit fitHsvRange(const std::vector<Hsv>& colours, const CalibrationParams& params);

/// How many of the colours pass the range (hsvInRange).
std::size_t countPassing(const std::vector<Hsv>& colours, const HsvRange& range);

/// A perception parameter file (the format of config/tool_tip_perception.yaml) from `base`'s text: its lines kept,
/// the values of h_min, h_max, s_min, s_max, v_min and v_max replaced by the range's (added at the end if base
/// lacks them), `header` (lines, each made a comment) put first. Throws std::invalid_argument when base sets one
/// of those keys twice.
std::string calibratedYaml(const std::string& base, const HsvRange& range, const std::string& header);

/// Writes text to path through a temporary file in the same directory and a rename: path is the old file or the
/// whole new one, never half of it. Throws std::runtime_error with the reason.
void writeFileAtomically(const std::string& path, const std::string& text);

}  // namespace tbnpb_perception
