#pragma once
/// @file One training sample: what the network and the losses need from a synced frame, in the
/// core's image conventions (ROS-free, LibTorch-free).

#include <cstdint>

#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "listereo/core/projection.h"
#include "listereo/core/stereo_camera.h"

namespace listereo::data {

struct TrainingSample {
  std::int64_t stamp_ns = 0;   ///< left image stamp [ns]
  cv::Mat left, right;         ///< rectified CV_8UC3 BGR
  cv::Mat sparse;              ///< CV_32FC1 [m], 0 = no LiDAR return: the projected scan
  /// CV_32FC1 [m], 0 = none, +Inf = no surface (sky: StereoLidarFrame::no_surface, as the depth_gt message holds
  /// it); empty when the frame has no ground truth
  cv::Mat gt;
  cv::Mat sparse_target;       ///< CV_32FC1 [m]: L_depth's self-supervised target when it is not `sparse` (empty = sparse)
  cv::Mat rings;               ///< CV_16UC1: laser ring of each return of `sparse` (kNoRing: none); empty = unknown
  StereoCamera camera;         ///< the rig, its size and principal point those of these images

  /// f*B [px*m]: disparity [px] = focalBaseline() / depth [m].
  double focalBaseline() const { return camera.focalBaseline(); }
  bool hasGroundTruth() const { return !gt.empty(); }
  cv::Size size() const { return left.size(); }
};

/// Builds a sample from a synced frame. The sparse depth is the frame's scan projected with
/// core's projectToSparseDepth (the nodelet's code), with the ring of each return (assignRings); a
/// frame without a scan must carry depth_sparse (bags made from KITTI's projected velodyne_raw),
/// and its sample has no rings.
/// @throws std::invalid_argument when images are not CV_8UC3 of rig.camera.size, there is
///         neither a scan nor a sparse depth image, or a depth image is not CV_32FC1 of that size.
TrainingSample makeTrainingSample(const StereoLidarFrame& frame, const StereoLidarRig& rig,
                                  const ProjectionOptions& projection);

}  // namespace listereo::data
