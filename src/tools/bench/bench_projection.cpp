// Projection of the real KITTI object scan (103,344 points) into the 1242x375 left image.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench_registry.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/projection.h"

namespace listereo::bench {
namespace {

Result projectObjectScan(const Context& ctx) {
  cv::setNumThreads(1);  // the projection is one loop on one core; keep OpenCV's setTo there too
  const std::string dir = ctx.data_dir + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png");
  if (left.empty()) throw std::runtime_error("cannot read " + dir + "left.png");
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  const PointBuffer points = PointBuffer::fromFloats(scan.xyzi.data(), scan.size());
  ProjectionOptions options;
  SparseDepth out;
  Result r;
  r.name = "projection_kitti_object_1242x375";
  r.times_ms = timeRuns(ctx.runs, [&] { projectToSparseDepth(points, rig.T_cam_lidar, rig.camera, options, out); });
  r.threads = 1;
  r.add("points", static_cast<double>(scan.size()));
  r.add("in_image", static_cast<double>(out.counts.in_image));
  return r;
}

const Registrar kProjection{"projection_kitti_object_1242x375",
                            "project the real 103,344-point KITTI object scan into 1242x375, one thread",
                            projectObjectScan};

}  // namespace
}  // namespace listereo::bench
