// The node's `points` message (nodelets::pointsMsg: organized XYZRGB, NaN beyond points_max_range) against
// the same cloud built as a pcl::PointCloud<pcl::PointXYZRGB> and converted with pcl_conversions'
// toROSMsg, at the node's defaults (decimation 2, 80 m) on the dense depth of the real KITTI object frame.
#include <functional>
#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>

#include "bench_registry.h"
#include "dense_frame.h"
#include "listereo/core/depth_conversions.h"
#include "output_messages.h"

namespace listereo::bench {
namespace {

constexpr int kDecimation = 2;
constexpr float kMaxRange = 80.f;  // [m]

// Times `build(frame, msg)`; the message's size is reported.
Result timeBuild(const Context& ctx, const std::string& name,
                 const std::function<void(const DenseFrame&, sensor_msgs::PointCloud2&)>& build) {
  const DenseFrame f = denseKittiObjectFrame(ctx.data_dir);
  sensor_msgs::PointCloud2 msg;
  Result r;
  r.name = name;
  r.times_ms = timeRuns(ctx.runs, [&] { build(f, msg); });
  r.add("points", static_cast<double>(msg.width) * msg.height);
  r.add("point_step", static_cast<double>(msg.point_step));
  return r;
}

Result handWritten(const Context& ctx) {
  return timeBuild(ctx, "points_msg_handwritten", [](const DenseFrame& f, sensor_msgs::PointCloud2& msg) {
    msg = nodelets::pointsMsg(f.depth, f.object.frame.left, f.object.rig.camera, kDecimation, kMaxRange, {});
  });
}

Result viaPcl(const Context& ctx) {
  return timeBuild(ctx, "points_msg_pcl", [](const DenseFrame& f, sensor_msgs::PointCloud2& msg) {
    const OrganizedCloud cloud =
        backProject(f.depth, f.object.frame.left, f.object.rig.camera, kDecimation, kMaxRange);
    pcl::PointCloud<pcl::PointXYZRGB> pc(static_cast<std::uint32_t>(cloud.width),
                                         static_cast<std::uint32_t>(cloud.height));
    pc.is_dense = false;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      const PointXYZRGB& p = cloud.points[i];
      pcl::PointXYZRGB& q = pc.points[i];
      q.x = p.x;
      q.y = p.y;
      q.z = p.z;
      q.r = p.r;
      q.g = p.g;
      q.b = p.b;
    }
    pcl::toROSMsg(pc, msg);
  });
}

const Registrar r1{"points_msg_handwritten",
                   "the node's points message (1242x375 dense depth, decimation 2, 80 m): nodelets::pointsMsg",
                   handWritten};
const Registrar r2{"points_msg_pcl", "the same cloud as pcl::PointCloud<pcl::PointXYZRGB> + pcl::toROSMsg", viaPcl};

}  // namespace
}  // namespace listereo::bench
