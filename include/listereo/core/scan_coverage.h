#pragma once
/// @file The part of the image the LiDAR scan covers vertically, and a mask of the part above it.
///
/// Not in the paper. Above the scanner's top ring (sky, tree tops, high facades) no return and no
/// ground truth constrain the network; only the photometric term does, and on a textureless sky it
/// does not. The published depth there is a guess (models/MODEL.md, "Known limit"), so the nodelet
/// blanks it by default instead of showing a sheet of points in the sky.
///
/// The top of the scan in a column is the highest return within a window of columns around it
/// (the top ring itself finds nothing where it looks into the sky, so a single column can only be
/// bounded by a lower ring); columns with no return in their window take the line between their
/// neighbours' tops. A ring stands for half a ring spacing on either side (the band a beam sweeps,
/// and the band the ground truth of KITTI and of listereo_sim covers), so that much is kept above it.

#include <vector>

#include <opencv2/core.hpp>

namespace listereo {

struct AboveScanMaskOptions {
  bool enabled = true;
  int margin = 2;    ///< [px] rows kept above the top of the scan beyond half a ring spacing
  int window = 64;   ///< [px] half-width of the column window whose highest return bounds a column
  /// With `enabled` false and a model whose confidence is a probability (a validity head): above the scan, no
  /// depth where the confidence is below this. Only the stereo constrains those pixels, so they need more
  /// evidence than the node's min_confidence asks below the top ring (core/confidence_threshold.h). 0 = off.
  double min_confidence = 0;  // the pipeline's default: kDefaultAboveScanMinConfidence (pipeline_options.h)
};

/// A copy of `o` that is enabled: the region above the scan whatever `o` publishes there.
inline AboveScanMaskOptions aboveScanRegion(AboveScanMaskOptions o) {
  o.enabled = true;
  return o;
}

struct ScanTop {
  std::vector<int> rows;  ///< per column, the top of the scan (see above); empty when there is no return at all
  int ring_spacing = 0;   ///< [px] lower quartile over columns of the rows between a column's two highest returns
};

/// @param sparse CV_32FC1 [m], > 0 = a return
/// @param window [px] as AboveScanMaskOptions::window (>= 0)
/// @throws std::invalid_argument for another type or a negative window
ScanTop scanTop(const cv::Mat& sparse, int window);

/// @return CV_8UC1 of the sparse image's size, 255 where a pixel lies more than half a ring spacing
///         plus `margin` rows above the top of the scan in its column; all 0 when disabled or when
///         there is no return
cv::Mat aboveScanMask(const cv::Mat& sparse, const AboveScanMaskOptions& options = {});

}  // namespace listereo
