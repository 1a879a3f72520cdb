#pragma once
// The bundled real KITTI object frame (test/fixtures/kitti_object) as the Engine takes it: both images and the
// scan projected into the left camera. The test target defines LISTEREO_TEST_DATA.

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/projection.h"

namespace listereo::test {

struct KittiFrame {
  cv::Mat left, right, sparse;  ///< BGR8, BGR8, CV_32FC1 [m] (0 = no return)
  StereoCamera camera;
};

/// Loaded once per test binary.
inline const KittiFrame& kittiObjectFrame() {
  static const KittiFrame frame = [] {
    const std::string dir = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";
    KittiFrame f;
    f.left = cv::imread(dir + "left.png", cv::IMREAD_COLOR);
    f.right = cv::imread(dir + "right.png", cv::IMREAD_COLOR);
    const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", f.left.size());
    const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
    f.sparse = projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar,
                                    rig.camera)
                   .depth;
    f.camera = rig.camera;
    return f;
  }();
  return frame;
}

}  // namespace listereo::test
