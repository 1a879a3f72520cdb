// The classical baselines, the LiDAR anchoring the Engine applies after the network, and the nodelet's
// mask above the scan, on the real KITTI object frame (1242x375): per-frame time.
#include <algorithm>
#include <functional>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "bench_registry.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/lidar_anchoring.h"
#include "listereo/core/projection.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/core/ip_basic.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/eval/baselines/sgbm_stereo.h"

namespace listereo::bench {
namespace {

struct ObjectFrame {
  cv::Mat left, right, sparse;
  StereoLidarRig rig;
};

ObjectFrame loadObjectFrame(const Context& ctx) {
  const std::string dir = ctx.data_dir + "/kitti_object/";
  ObjectFrame f;
  f.left = cv::imread(dir + "left.png");
  f.right = cv::imread(dir + "right.png");
  if (f.left.empty() || f.right.empty()) throw std::runtime_error("cannot read the stereo pair in " + dir);
  f.rig = loadKittiObjectCalib(dir + "calib.txt", f.left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  f.sparse = projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), f.rig.T_cam_lidar,
                                  f.rig.camera)
                 .depth;
  return f;
}

// OpenCV parallelises SGBM and the filters over all cores; the figures say how many.
Result timeBaseline(const Context& ctx, const std::string& name, const std::function<void(const ObjectFrame&)>& run) {
  const ObjectFrame f = loadObjectFrame(ctx);
  Result r;
  r.name = name;
  r.threads = cv::getNumThreads();
  r.times_ms = timeRuns(std::max(5, ctx.runs / 5), [&] { run(f); }, 1);
  return r;
}

const Registrar kIpBasic{"baseline_ip_basic_1242x375", "IP-Basic fast completion with extrapolation, real KITTI frame",
                         [](const Context& c) {
                           return timeBaseline(c, "baseline_ip_basic_1242x375",
                                               [](const ObjectFrame& f) { ipBasicComplete(f.sparse); });
                         }};
const Registrar kNearest{"baseline_nearest_fill_1242x375", "nearest-neighbour fill of the sparse depth, real KITTI frame",
                         [](const Context& c) {
                           return timeBaseline(c, "baseline_nearest_fill_1242x375",
                                               [](const ObjectFrame& f) { nearestFill(f.sparse); });
                         }};
const Registrar kSgbm{"baseline_sgbm_1242x375", "OpenCV StereoSGBM (3-way, 192 disparities, 5x5), real KITTI frame",
                      [](const Context& c) {
                        return timeBaseline(c, "baseline_sgbm_1242x375", [](const ObjectFrame& f) {
                          eval::sgbmStereo(f.left, f.right, f.rig.camera);
                        });
                      }};

// A dense depth 10 % too far stands in for the network's output: the cost does not depend on its values.
const Registrar kAnchoring{"core_lidar_anchoring_1242x375", "LiDAR anchoring of a dense depth (Engine post-step), real KITTI frame",
                           [](const Context& c) {
                             const cv::Mat dense = ipBasicComplete(loadObjectFrame(c).sparse) * 1.1;
                             return timeBaseline(c, "core_lidar_anchoring_1242x375", [&](const ObjectFrame& f) {
                               anchorToLidar(dense, f.sparse);
                             });
                           }};

const Registrar kAboveScan{"core_above_scan_mask_1242x375", "mask above the scan's top ring (nodelet post-step), real KITTI frame",
                           [](const Context& c) {
                             return timeBaseline(c, "core_above_scan_mask_1242x375",
                                                 [](const ObjectFrame& f) { aboveScanMask(f.sparse); });
                           }};

}  // namespace
}  // namespace listereo::bench
