#include "listereo/data/training_sample.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "listereo/data/scan_rings.h"

namespace listereo::data {
namespace {

std::string describe(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows) + " type " + std::to_string(m.type());
}

void requireImage(const cv::Mat& m, const cv::Size& size, const char* what, std::int64_t stamp) {
  if (m.type() != CV_8UC3 || m.size() != size)
    throw std::invalid_argument(std::string("training sample at stamp ") + std::to_string(stamp) + ": " + what +
                                " must be CV_8UC3 " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + ", got " + describe(m));
}

void requireDepth(const cv::Mat& m, const cv::Size& size, const char* what, std::int64_t stamp) {
  if (m.type() != CV_32FC1 || m.size() != size)
    throw std::invalid_argument(std::string("training sample at stamp ") + std::to_string(stamp) + ": " + what +
                                " must be CV_32FC1 " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + ", got " + describe(m));
}

}  // namespace

TrainingSample makeTrainingSample(const StereoLidarFrame& frame, const StereoLidarRig& rig,
                                  const ProjectionOptions& projection) {
  const cv::Size size = rig.camera.size;
  requireImage(frame.left, size, "left image", frame.stamp_ns);
  requireImage(frame.right, size, "right image", frame.stamp_ns);
  TrainingSample s;
  s.stamp_ns = frame.stamp_ns;
  s.left = frame.left;
  s.right = frame.right;
  s.camera = rig.camera;
  if (!(s.focalBaseline() > 0))
    throw std::invalid_argument("training sample at stamp " + std::to_string(frame.stamp_ns) +
                                ": f*B must be positive (check the right camera_info P(0,3))");
  if (frame.scan.size() > 0) {
    // One projection gives depth and ring: the ring rides in the intensity slot of each point.
    std::vector<float> xyzr = frame.scan.xyzi;
    const std::vector<std::uint16_t> rings = assignRings(frame.scan).ring;
    for (std::size_t i = 0; i < rings.size(); ++i) xyzr[4 * i + 3] = static_cast<float>(rings[i]);
    ProjectionOptions with_ring = projection;
    with_ring.with_intensity = true;
    const SparseDepth projected =
        projectToSparseDepth(PointBuffer::fromFloats(xyzr.data(), frame.scan.size()), rig.T_cam_lidar, rig.camera,
                             with_ring);
    s.sparse = projected.depth;
    projected.intensity.convertTo(s.rings, CV_16UC1);
    s.rings.setTo(kNoRing, s.sparse == 0);  // where no return landed (its intensity image holds 0 there)
  } else if (!frame.depth_sparse.empty()) {
    requireDepth(frame.depth_sparse, size, "depth_sparse", frame.stamp_ns);
    s.sparse = frame.depth_sparse;
  } else {
    throw std::invalid_argument("training sample at stamp " + std::to_string(frame.stamp_ns) +
                                ": the frame has neither a LiDAR scan nor a sparse depth image");
  }
  if (!frame.depth_gt.empty()) {
    requireDepth(frame.depth_gt, size, "depth_gt", frame.stamp_ns);
    s.gt = frame.depth_gt;
    if (!frame.no_surface.empty()) {  // the validity head's negatives (net/validity_loss.h)
      s.gt = frame.depth_gt.clone();
      s.gt.setTo(std::numeric_limits<float>::infinity(), frame.no_surface);
    }
  }
  return s;
}

}  // namespace listereo::data
