// listereo_project: projects one KITTI object-format frame (calib.txt, left.png, lidar.bin)
// into the left camera and writes the sparse depth as a KITTI 16-bit PNG plus coloured views.
// With no arguments it uses the bundled real frame (test/fixtures/kitti_object).
#include <filesystem>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/pipeline_options.h"
#include "listereo/core/projection.h"
#include "listereo/core/visualization.h"
#include "listereo/util/command_line.h"
#include "listereo/util/image_file.h"
#include "listereo/util/package_paths.h"
#include "listereo/util/write_signals.h"

namespace fs = std::filesystem;
using namespace listereo;

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  std::string frame, config;  // default: the package's (found at run time, package_paths.h)
  std::string out_dir = "out/demo";
  util::CommandLine cl("listereo_project", "[--frame DIR] [--out DIR] [--config FILE]",
                       "Projects one KITTI object-format frame into the left camera and writes the sparse depth as a KITTI\n"
                       "16-bit PNG plus coloured views.");
  cl.option("--frame", frame, "DIR", "calib.txt, left.png, lidar.bin (KITTI object format); default: the bundled frame");
  cl.option("--out", out_dir, "DIR", "where to write sparse_depth.png, sparse_depth_color.png, sparse_overlay.png");
  cl.option("--config", config, "FILE", "pipeline YAML (min_range/max_range [m], ...; default: the package's config/pipeline.yaml)");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  try {
    if (frame.empty()) frame = util::packageFile("test/fixtures/kitti_object");
    if (config.empty()) config = util::packageFile("config/pipeline.yaml");
    const ProjectionOptions options = loadPipelineOptions(config).projection;

    const cv::Mat left = cv::imread(frame + "/left.png", cv::IMREAD_COLOR);
    if (left.empty()) throw std::runtime_error("cannot read " + frame + "/left.png");
    const StereoLidarRig rig = loadKittiObjectCalib(frame + "/calib.txt", left.size());
    const LidarScan scan = readVelodyneBin(frame + "/lidar.bin");
    const SparseDepth sparse =
        projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera, options);

    fs::create_directories(out_dir);
    writeDepthPng(out_dir + "/sparse_depth.png", sparse.depth);
    util::writeImageFile(out_dir + "/sparse_depth_color.png", overlaySparseDepth(cv::Mat::zeros(left.size(), CV_8UC3), sparse.depth));
    util::writeImageFile(out_dir + "/sparse_overlay.png", overlaySparseDepth(left, sparse.depth));

    const ProjectionCounts& c = sparse.counts;
    std::cout << "camera: fx=" << rig.camera.fx << " px, baseline=" << rig.camera.baseline << " m, "
              << rig.camera.size.width << "x" << rig.camera.size.height << "\n"
              << "points: " << c.total << " total, " << c.in_image << " in the image, " << c.occluded
              << " occluded, " << c.behind << " behind the camera, " << c.outside_image << " outside the image, "
              << c.out_of_range << " out of range, " << c.non_finite << " non-finite\n"
              << "wrote " << out_dir << "/sparse_depth.png (KITTI 16-bit, m*256), sparse_depth_color.png, "
              << "sparse_overlay.png\n";
  } catch (const std::exception& e) {
    std::cerr << "listereo_project: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
