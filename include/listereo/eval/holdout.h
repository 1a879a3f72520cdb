#pragma once
/// @file The hold-out protocols: which LiDAR returns a method gets as input, and which it is
/// scored on where a frame has no ground truth.
///
///   pixels:F        a fraction F of the sparse pixels, by pixel hash (holdOutSparse). The easy
///                   task: a withheld pixel's neighbours on its ring stay in the input.
///   rings:K         every K-th laser ring withheld (rings K-1, 2K-1, ...): depth between the rings.
///   input-rings:K   only every K-th ring kept (rings 0, K, 2K, ...): a sparser sensor emulated,
///                   e.g. input-rings:4 turns an HDL-64 into a 16-beam scan; the rest is the target.
///   rows:K          for data that carries only a sparse depth image (no scan, no rings): every K-th
///                   image row that holds returns withheld.
///   none            every return is input (frames with ground truth).
/// The rings come from assignRings (scan_rings.h). Input and target never share a pixel.

#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "listereo/core/projection.h"
#include "listereo/data/scan_rings.h"
#include "listereo/data/sparsity.h"

namespace listereo::eval {

struct HoldoutSpec {
  enum class Kind { kNone, kPixels, kRings, kInputRings, kRows };
  Kind kind = Kind::kPixels;
  double fraction = 0.2;          ///< pixels: withheld fraction in (0, 1)
  int period = 4;                 ///< rings, input-rings, rows: K >= 2
  std::uint64_t seed = 20181001;  ///< pixels: the pixel hash's seed

  /// "none", "pixels:F", "rings:K", "input-rings:K", "rows:K".
  /// @throws std::invalid_argument naming the text and what is allowed
  static HoldoutSpec parse(const std::string& text);
  std::string str() const;
  /// Whether the split needs the scan's points (rings) rather than a sparse depth image.
  bool needsScan() const { return kind == Kind::kRings || kind == Kind::kInputRings; }
  /// rings / input-rings: whether ring k is withheld from the input.
  bool withholdsRing(int ring) const;
};

/// What a ring split did, for the report.
struct RingSplitInfo {
  int rings = 0;                   ///< rings in the scan
  data::RingSource source = data::RingSource::kField;
  std::size_t withheld_points = 0;  ///< returns of withheld rings
  std::size_t shared_pixels = 0;    ///< target pixels dropped because an input return fell on them too
};

/// The sparse depth image split by a pixel-level spec (pixels, rows, none).
/// @param sparse CV_32FC1 [m], 0 = no return
/// @throws std::invalid_argument for a spec that needs the scan, or a wrong type
data::HeldOutSplit holdOut(const cv::Mat& sparse, const HoldoutSpec& spec);

/// The scan split by rings and projected: input = the kept rings' returns, target = the withheld
/// rings' returns less any pixel an input return also fell on (z-buffer per side).
/// @param T_cam_lidar, camera, projection as projectToSparseDepth
/// @throws std::invalid_argument for a spec that is not a ring spec, or a scan without rings
data::HeldOutSplit holdOutRings(const LidarScan& scan, const HoldoutSpec& spec, const Eigen::Isometry3d& T_cam_lidar,
                                const StereoCamera& camera, const ProjectionOptions& projection, RingSplitInfo* info = nullptr);

}  // namespace listereo::eval
