#include "listereo/eval/holdout.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace listereo::eval {
namespace {

const char* const kAllowed = "none, pixels:F (0 < F < 1), rings:K, input-rings:K or rows:K (K >= 2)";

SparseDepth project(const std::vector<float>& xyzi, const Eigen::Isometry3d& T, const StereoCamera& camera,
                    const ProjectionOptions& o) {
  return projectToSparseDepth(PointBuffer::fromFloats(xyzi.data(), xyzi.size() / 4), T, camera, o);
}

}  // namespace

HoldoutSpec HoldoutSpec::parse(const std::string& text) {
  const auto fail = [&]() -> HoldoutSpec {
    throw std::invalid_argument("hold-out '" + text + "' is not one of " + kAllowed);
  };
  HoldoutSpec s;
  if (text == "none") {
    s.kind = Kind::kNone;
    return s;
  }
  const auto colon = text.find(':');
  if (colon == std::string::npos) return fail();
  const std::string name = text.substr(0, colon), value = text.substr(colon + 1);
  std::size_t used = 0;
  try {
    if (name == "pixels") {
      s.kind = Kind::kPixels;
      s.fraction = std::stod(value, &used);
      if (!(s.fraction > 0 && s.fraction < 1)) return fail();
    } else {
      s.kind = name == "rings" ? Kind::kRings : name == "input-rings" ? Kind::kInputRings : name == "rows" ? Kind::kRows
                                                                                                           : Kind::kNone;
      if (s.kind == Kind::kNone) return fail();
      s.period = std::stoi(value, &used);
      if (s.period < 2) return fail();
    }
  } catch (const std::logic_error&) {
    return fail();
  }
  if (used != value.size()) return fail();
  return s;
}

std::string HoldoutSpec::str() const {
  std::ostringstream s;
  switch (kind) {
    case Kind::kNone: return "none";
    case Kind::kPixels: s << "pixels:" << fraction; break;
    case Kind::kRings: s << "rings:" << period; break;
    case Kind::kInputRings: s << "input-rings:" << period; break;
    case Kind::kRows: s << "rows:" << period; break;
  }
  return s.str();
}

bool HoldoutSpec::withholdsRing(int ring) const {
  if (ring < 0) return false;
  if (kind == Kind::kRings) return ring % period == period - 1;
  if (kind == Kind::kInputRings) return ring % period != 0;
  return false;
}

data::HeldOutSplit holdOut(const cv::Mat& sparse, const HoldoutSpec& spec) {
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("holdOut: expected CV_32FC1 depth [m]");
  switch (spec.kind) {
    case HoldoutSpec::Kind::kNone: return {sparse.clone(), cv::Mat::zeros(sparse.size(), CV_32FC1)};
    case HoldoutSpec::Kind::kPixels: return data::holdOutSparse(sparse, spec.fraction, spec.seed);
    case HoldoutSpec::Kind::kRows: {
      data::HeldOutSplit s{sparse.clone(), cv::Mat::zeros(sparse.size(), CV_32FC1)};
      int occupied = 0;
      for (int r = 0; r < sparse.rows; ++r) {
        if (cv::countNonZero(sparse.row(r) > 0) == 0) continue;  // NaN > 0 is false: no return
        if (occupied++ % spec.period != spec.period - 1) continue;
        s.input.row(r).setTo(0.f);
        sparse.row(r).copyTo(s.target.row(r), sparse.row(r) > 0);
      }
      s.input.setTo(0.f, ~(s.input > 0));  // NaN / negative: no return
      return s;
    }
    default: throw std::invalid_argument("holdOut: " + spec.str() + " withholds rings: it needs the scan, not a depth image");
  }
}

data::HeldOutSplit holdOutRings(const LidarScan& scan, const HoldoutSpec& spec, const Eigen::Isometry3d& T_cam_lidar,
                                const StereoCamera& camera, const ProjectionOptions& projection, RingSplitInfo* info) {
  if (!spec.needsScan()) throw std::invalid_argument("holdOutRings: " + spec.str() + " is not a ring hold-out");
  const data::ScanRings rings = data::assignRings(scan);
  if (rings.count < spec.period)
    throw std::invalid_argument("holdOutRings: " + spec.str() + " on a scan of " + std::to_string(rings.count) +
                                " rings (from its " + data::ringSourceName(rings.source) + ")");
  std::vector<float> kept, withheld;
  kept.reserve(scan.xyzi.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (rings.ring[i] == data::kNoRing) continue;
    auto& side = spec.withholdsRing(rings.ring[i]) ? withheld : kept;
    side.insert(side.end(), &scan.xyzi[4 * i], &scan.xyzi[4 * i] + 4);
  }
  data::HeldOutSplit s{project(kept, T_cam_lidar, camera, projection).depth,
                       project(withheld, T_cam_lidar, camera, projection).depth};
  const cv::Mat shared = (s.input > 0) & (s.target > 0);
  if (info) {
    info->rings = rings.count;
    info->source = rings.source;
    info->withheld_points = withheld.size() / 4;
    info->shared_pixels = static_cast<std::size_t>(cv::countNonZero(shared));
  }
  s.target.setTo(0.f, shared);
  return s;
}

}  // namespace listereo::eval
