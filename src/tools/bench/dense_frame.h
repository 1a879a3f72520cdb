#pragma once
// The real KITTI object frame with a dense depth (nearest fill of its projected scan): the input of the
// cloud benchmarks (bench_cloud_io.cpp, bench_points.cpp), as the demo and the node see a dense depth.

#include <string>

#include "listereo/core/kitti/object.h"
#include "listereo/core/projection.h"
#include "listereo/core/nearest_fill.h"

namespace listereo::bench {

struct DenseFrame {
  KittiObjectFrame object;
  cv::Mat depth;  ///< CV_32FC1 [m] at every pixel
};

inline DenseFrame denseKittiObjectFrame(const std::string& data_dir) {
  DenseFrame f{loadKittiObjectFrame(listKittiObjectFrames(data_dir + "/kitti_object").front(), 0), {}};
  const auto& scan = f.object.frame.scan;
  const cv::Mat sparse =
      projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), f.object.rig.T_cam_lidar,
                           f.object.rig.camera)
          .depth;
  f.depth = nearestFill(sparse);
  return f;
}

}  // namespace listereo::bench
