// Cloud files as the demo writes them (listereo_demo_recorder: every pixel of the dense depth of the
// real KITTI object frame back-projected, to 80 m): the hand-written PLY writer (core/ply_io.h) against
// PCL's (the finite points copied into a pcl::PointCloud<pcl::PointXYZRGB>, binary, no camera element:
// the same vertices in the same format), and PCL's binary PCD for comparison.
#include <filesystem>
#include <functional>
#include <string>
#include <unistd.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "bench_registry.h"
#include "dense_frame.h"
#include "listereo/core/ply_io.h"

namespace listereo::bench {
namespace {

namespace fs = std::filesystem;

struct DemoCloud {
  OrganizedCloud cloud;
  fs::path dir = fs::temp_directory_path() / ("listereo_bench_cloud_" + std::to_string(::getpid()));
  explicit DemoCloud(const Context& ctx) {
    const DenseFrame f = denseKittiObjectFrame(ctx.data_dir);
    cloud = backProject(f.depth, f.object.frame.left, f.object.rig.camera, 1, 80.f);
    fs::create_directories(dir);
  }
  ~DemoCloud() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

pcl::PointCloud<pcl::PointXYZRGB> toPcl(const OrganizedCloud& cloud) {
  pcl::PointCloud<pcl::PointXYZRGB> out;
  out.reserve(cloud.points.size());
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.z)) continue;
    pcl::PointXYZRGB q(p.r, p.g, p.b);
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    out.push_back(q);
  }
  return out;
}

// Times `write(path, cloud)` of the demo's cloud into `file_name`; the file's size is reported.
Result timeWrite(const Context& ctx, const std::string& name, const std::string& file_name,
                 const std::function<void(const std::string&, const OrganizedCloud&)>& write) {
  const DemoCloud demo(ctx);
  const std::string file = (demo.dir / file_name).string();
  Result r;
  r.name = name;
  r.times_ms = timeRuns(ctx.runs, [&] { write(file, demo.cloud); });
  r.add("points", static_cast<double>(demo.cloud.points.size()));
  r.add("bytes", static_cast<double>(fs::file_size(file)));
  return r;
}

Result plyHandWritten(const Context& ctx) {
  return timeWrite(ctx, "cloud_ply_write_handwritten", "cloud.ply",
                   [](const std::string& f, const OrganizedCloud& c) { writePly(f, c); });
}

Result plyPcl(const Context& ctx) {
  return timeWrite(ctx, "cloud_ply_write_pcl", "cloud.ply", [](const std::string& f, const OrganizedCloud& c) {
    pcl::PLYWriter().write(f, toPcl(c), /*binary=*/true, /*use_camera=*/false);
  });
}

Result pcdPcl(const Context& ctx) {
  return timeWrite(ctx, "cloud_pcd_write_pcl", "cloud.pcd",
                   [](const std::string& f, const OrganizedCloud& c) { pcl::io::savePCDFileBinary(f, toPcl(c)); });
}

const Registrar r1{"cloud_ply_write_handwritten", "the demo's dense cloud (466k pixels, to 80 m) as binary PLY, core/ply_io.h",
                   plyHandWritten};
const Registrar r2{"cloud_ply_write_pcl", "the same cloud and format with PCL (copy into pcl::PointCloud + PLYWriter)",
                   plyPcl};
const Registrar r3{"cloud_pcd_write_pcl", "the same cloud as binary PCD with PCL (copy + savePCDFileBinary)", pcdPcl};

}  // namespace
}  // namespace listereo::bench
