#include "listereo/rosio/conversions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>
#include <sensor_msgs/distortion_models.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>

namespace listereo::rosio {
namespace {

namespace enc = sensor_msgs::image_encodings;

void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument(msg);
}

std::string imageName(const sensor_msgs::Image& msg) {
  return "image (frame " + (msg.header.frame_id.empty() ? std::string("?") : msg.header.frame_id) + ")";
}

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

/// A Mat header over the message bytes after checking that step and data hold the image. Every
/// size is computed in 64 bits from 32-bit fields, so no product can wrap around.
cv::Mat viewOf(const sensor_msgs::Image& msg, int cv_type) {
  constexpr std::uint64_t kMaxSide = std::numeric_limits<int>::max();  // cv::Mat's rows and cols are int
  const std::uint64_t row_bytes = std::uint64_t{msg.width} * CV_ELEM_SIZE(cv_type);
  const std::uint64_t image_bytes = std::uint64_t{msg.step} * msg.height;
  require(msg.width > 0 && msg.height > 0, imageName(msg) + ": empty (width or height is 0)");
  require(msg.width <= kMaxSide && msg.height <= kMaxSide,
          imageName(msg) + ": " + std::to_string(msg.width) + "x" + std::to_string(msg.height) +
              " is larger than an image can be (at most " + std::to_string(kMaxSide) + " per side)");
  require(msg.step >= row_bytes, imageName(msg) + ": step " + std::to_string(msg.step) + " is less than width*" +
                                     std::to_string(CV_ELEM_SIZE(cv_type)) + " bytes for " + msg.encoding);
  require(msg.step % CV_ELEM_SIZE1(cv_type) == 0,
          imageName(msg) + ": step " + std::to_string(msg.step) + " is not a multiple of the channel size");
  // Exactly, as sensor_msgs/Image defines it (and cv_bridge requires).
  require(msg.data.size() == image_bytes, imageName(msg) + ": data has " + std::to_string(msg.data.size()) +
                                              " bytes, expected step*height = " + std::to_string(image_bytes));
  // cv_bridge does not swap bytes: a 16- or 32-bit image in the other byte order would be misread.
  require(CV_ELEM_SIZE1(cv_type) == 1 || static_cast<bool>(msg.is_bigendian) == hostIsBigEndian(),
          imageName(msg) + ": " + msg.encoding + " data in the other byte order (is_bigendian " +
              std::to_string(msg.is_bigendian) + ") is not supported");
  return cv::Mat(static_cast<int>(msg.height), static_cast<int>(msg.width), cv_type,
                 const_cast<std::uint8_t*>(msg.data.data()), msg.step);
}

const sensor_msgs::PointField* findField(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::size_t floatFieldOffset(const sensor_msgs::PointCloud2& cloud, const std::string& name) {
  const sensor_msgs::PointField* f = findField(cloud, name);
  require(f != nullptr, "PointCloud2 (frame " + cloud.header.frame_id + "): no field \"" + name +
                            "\" (x, y, z are required)");
  require(f->datatype == sensor_msgs::PointField::FLOAT32 && f->count == 1,
          "PointCloud2 (frame " + cloud.header.frame_id + "): field \"" + name + "\" must be one FLOAT32, got datatype " +
              std::to_string(f->datatype) + " count " + std::to_string(f->count));
  require(std::uint64_t{f->offset} + 4 <= cloud.point_step, "PointCloud2: field \"" + name + "\" at offset " +
                                                 std::to_string(f->offset) + " does not fit point_step " +
                                                 std::to_string(cloud.point_step));
  return f->offset;
}

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

}  // namespace

ProjectionMatrix projectionFromCameraInfo(const sensor_msgs::CameraInfo& info) {
  ProjectionMatrix P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) P(r, c) = info.P[4 * r + c];
  return P;
}

StereoCamera stereoCameraFromInfos(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right) {
  for (const auto* info : {&left, &right}) {
    const std::string which = std::string(info == &left ? "left" : "right") + " camera_info (frame " +
                              info->header.frame_id + ")";
    require(info->width > 0 && info->height > 0, which + " has no image size");
    constexpr std::uint32_t kMaxSide = std::numeric_limits<int>::max();  // cv::Size holds int
    require(info->width <= kMaxSide && info->height <= kMaxSide,
            which + ": image size " + std::to_string(info->width) + "x" + std::to_string(info->height) +
                " is larger than an image can be");
    constexpr std::uint32_t kMinSide = StereoCamera::kMinImageSide;
    require(info->width >= kMinSide && info->height >= kMinSide,
            which + ": image size " + std::to_string(info->width) + "x" + std::to_string(info->height) +
                " px is below the smallest the network runs on, " + std::to_string(kMinSide) + "x" +
                std::to_string(kMinSide) + " px");
  }
  const cv::Size ls(static_cast<int>(left.width), static_cast<int>(left.height));
  const cv::Size rs(static_cast<int>(right.width), static_cast<int>(right.height));
  try {
    return StereoCamera::fromProjections(projectionFromCameraInfo(left), projectionFromCameraInfo(right), ls, rs);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("camera_info P matrices (left ") + left.header.frame_id + ", right " +
                                right.header.frame_id + "): " + e.what());
  }
}

std::string distortionProblem(const sensor_msgs::CameraInfo& info) {
  double largest = 0;
  for (const double d : info.D) largest = std::max(largest, std::abs(d));
  if (largest == 0) return "";
  return "camera_info (frame " + info.header.frame_id + ") has non-zero distortion D (largest |D| " +
         std::to_string(largest) + ", model \"" + info.distortion_model +
         "\"): as image_pipeline does, the images are taken as rectified and only P is used; subscribe to "
         "image_rect_color, not image_raw, or the depth will be wrong";
}

sensor_msgs::CameraInfo cameraInfoFromStereo(const StereoCamera& camera, bool right_camera,
                                             const std_msgs::Header& header) {
  sensor_msgs::CameraInfo info;
  info.header = header;
  info.width = static_cast<std::uint32_t>(camera.size.width);
  info.height = static_cast<std::uint32_t>(camera.size.height);
  info.distortion_model = sensor_msgs::distortion_models::PLUMB_BOB;
  info.D.assign(5, 0.0);  // the images are rectified
  const double cx = right_camera ? camera.cx - camera.doffs : camera.cx;
  info.K = {camera.fx, 0, cx, 0, camera.fy, camera.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double tx = right_camera ? -camera.fx * camera.baseline : 0.0;
  info.P = {camera.fx, 0, cx, tx, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0};
  return info;
}

namespace {

// The encodings cv_bridge turns into bgr8 (cv_bridge::toCvShare's colour conversions).
const char* const kColourEncodings =
    "bgr8 (shared), rgb8, bgra8, rgba8, mono8, yuv422, bayer_rggb8, bayer_bggr8, bayer_gbrg8, bayer_grbg8, "
    "and the 16-bit bgr16, rgb16, bgra16, rgba16, mono16, bayer_*16 (scaled by 255/65535)";

// cv_bridge's bgr8 image of `msg`, after the size checks cv_bridge does not make (viewOf): its own
// bytes for bgr8 (tracked by `owner`, may be null while `msg` outlives the result), converted otherwise.
cv_bridge::CvImageConstPtr bgrShare(const sensor_msgs::Image& msg, const boost::shared_ptr<void const>& owner) {
  const bool colour = enc::isColor(msg.encoding) || enc::isMono(msg.encoding) || enc::isBayer(msg.encoding) ||
                      msg.encoding == enc::YUV422;
  require(colour, imageName(msg) + ": encoding \"" + msg.encoding + "\" is not supported for colour images (expected " +
                      kColourEncodings + ")");
  viewOf(msg, cv_bridge::getCvType(msg.encoding));
  try {
    return cv_bridge::toCvShare(msg, owner, enc::BGR8);
  } catch (const std::exception& e) {  // cv_bridge::Exception, cv::Exception
    throw std::invalid_argument(imageName(msg) + ": cv_bridge cannot convert \"" + msg.encoding + "\" to bgr8: " + e.what());
  }
}

}  // namespace

cv_bridge::CvImageConstPtr colorImageShare(const sensor_msgs::ImageConstPtr& msg) {
  require(msg != nullptr, "colour image: no message");
  return bgrShare(*msg, msg);
}

cv::Mat colorImageFromMsg(const sensor_msgs::Image& msg) {
  const cv_bridge::CvImageConstPtr bgr = bgrShare(msg, nullptr);
  const bool shared = bgr->image.data == msg.data.data();
  return shared ? bgr->image.clone() : bgr->image;
}

cv::Mat depthImageFromMsg(const sensor_msgs::Image& msg) {
  const bool metres = msg.encoding == enc::TYPE_32FC1, millimetres = msg.encoding == enc::TYPE_16UC1;
  require(metres || millimetres, imageName(msg) + ": encoding \"" + msg.encoding +
                                     "\" is not supported for depth images (expected 32FC1 [m] or 16UC1 [mm], REP 118)");
  viewOf(msg, metres ? CV_32FC1 : CV_16UC1);
  cv::Mat depth;
  try {  // cv_bridge's view in the message's own encoding
    const cv::Mat view = cv_bridge::toCvShare(msg, nullptr)->image;
    view.convertTo(depth, CV_32FC1, metres ? 1.0 : 1e-3);  // a copy in metres either way
  } catch (const std::exception& e) {
    throw std::invalid_argument(imageName(msg) + ": cv_bridge cannot read \"" + msg.encoding + "\": " + e.what());
  }
  for (int r = 0; r < depth.rows; ++r) {
    float* row = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c)
      if (!std::isfinite(row[c]) || row[c] <= 0.f) row[c] = 0.f;
  }
  return depth;
}

sensor_msgs::Image colorImageToMsg(const cv::Mat& bgr, const std_msgs::Header& header) {
  require(bgr.type() == CV_8UC3, "colour image must be CV_8UC3 (BGR)");
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, enc::BGR8, bgr).toImageMsg(msg);
  return msg;
}

sensor_msgs::Image depthImageToMsg(const cv::Mat& depth, const std_msgs::Header& header) {
  require(depth.type() == CV_32FC1, "depth image must be CV_32FC1 [m]");
  sensor_msgs::Image msg;
  cv_bridge::CvImage(header, enc::TYPE_32FC1, depth).toImageMsg(msg);
  // In the message's own bytes: NaN where there is no measurement (0, negative, NaN or Inf).
  cv::Mat out(depth.rows, depth.cols, CV_32FC1, msg.data.data(), msg.step);
  for (int r = 0; r < out.rows; ++r) {
    float* row = out.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c)
      if (!(std::isfinite(row[c]) && row[c] > 0.f)) row[c] = std::numeric_limits<float>::quiet_NaN();
  }
  return msg;
}

PointBuffer pointBufferFromCloud(const sensor_msgs::PointCloud2& cloud) {
  const std::string name = "PointCloud2 (frame " + cloud.header.frame_id + ")";
  require(!cloud.is_bigendian || hostIsBigEndian(), name + ": big-endian data is not supported");
  PointBuffer b;
  // width*height and width*point_step of two 32-bit fields fit in 64 bits; the data check divides
  // instead of multiplying, so a crafted header cannot wrap any product around.
  const std::uint64_t count = std::uint64_t{cloud.width} * cloud.height;
  b.stride = cloud.point_step;
  b.x_offset = floatFieldOffset(cloud, "x");  // also ensures point_step >= 4
  b.y_offset = floatFieldOffset(cloud, "y");
  b.z_offset = floatFieldOffset(cloud, "z");
  // The data first: a header that claims more points than the message holds (width = height = 2^30,
  // row_step 0) is that, whatever its row_step says.
  const std::uint64_t held = cloud.data.size() / cloud.point_step;
  require(count <= held, name + ": data has " + std::to_string(cloud.data.size()) + " bytes, " + std::to_string(held) +
                             " points of point_step " + std::to_string(cloud.point_step) + ", but width*height = " +
                             std::to_string(cloud.width) + "*" + std::to_string(cloud.height) + " = " +
                             std::to_string(count) + " points");
  const std::uint64_t row_bytes = std::uint64_t{cloud.width} * cloud.point_step;
  require(cloud.height <= 1 || cloud.row_step == row_bytes,
          name + (cloud.row_step < row_bytes ? ": row_step " + std::to_string(cloud.row_step) +
                                                   " is less than width*point_step = " + std::to_string(row_bytes) +
                                                   " (rows would overlap)"
                                             : ": rows are padded: row_step " + std::to_string(cloud.row_step) +
                                                   " != width*point_step = " + std::to_string(row_bytes) +
                                                   ", not supported"));
  b.count = static_cast<std::size_t>(count);
  for (const char* intensity : {"intensity", "i"}) {
    const sensor_msgs::PointField* f = findField(cloud, intensity);
    if (f && f->datatype == sensor_msgs::PointField::FLOAT32 && std::uint64_t{f->offset} + 4 <= cloud.point_step) {
      b.intensity_offset = static_cast<int>(f->offset);
      break;
    }
  }
  b.data = cloud.data.data();
  return b;
}

LidarScan lidarScanFromCloud(const sensor_msgs::PointCloud2& cloud) {
  const PointBuffer b = pointBufferFromCloud(cloud);
  const sensor_msgs::PointField* ring = findField(cloud, "ring");
  const bool has_ring = ring && ring->datatype == sensor_msgs::PointField::UINT16 &&
                        std::uint64_t{ring->offset} + 2 <= b.stride;
  LidarScan scan;
  scan.xyzi.resize(4 * b.count);
  if (has_ring) scan.ring.resize(b.count);
  for (std::size_t i = 0; i < b.count; ++i) {
    const std::uint8_t* p = b.data + i * b.stride;
    float* out = &scan.xyzi[4 * i];
    std::memcpy(&out[0], p + b.x_offset, 4);
    std::memcpy(&out[1], p + b.y_offset, 4);
    std::memcpy(&out[2], p + b.z_offset, 4);
    if (b.intensity_offset >= 0) std::memcpy(&out[3], p + b.intensity_offset, 4);
    else out[3] = 0.f;
    if (has_ring) std::memcpy(&scan.ring[i], p + ring->offset, 2);
  }
  return scan;
}

sensor_msgs::PointCloud2 cloudFromLidarScan(const LidarScan& scan, const std_msgs::Header& header) {
  require(scan.xyzi.size() % 4 == 0, "LidarScan: xyzi holds " + std::to_string(scan.xyzi.size()) +
                                         " floats, not a multiple of 4");
  const std::size_t n = scan.size();
  const bool has_ring = !scan.ring.empty();
  require(!has_ring || scan.ring.size() == n, "LidarScan: " + std::to_string(scan.ring.size()) + " rings for " +
                                                  std::to_string(n) + " points");
  sensor_msgs::PointCloud2 cloud;
  cloud.header = header;
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(n);
  cloud.fields = {field("x", 0, sensor_msgs::PointField::FLOAT32), field("y", 4, sensor_msgs::PointField::FLOAT32),
                  field("z", 8, sensor_msgs::PointField::FLOAT32),
                  field("intensity", 12, sensor_msgs::PointField::FLOAT32)};
  if (has_ring) cloud.fields.push_back(field("ring", 16, sensor_msgs::PointField::UINT16));
  cloud.is_bigendian = hostIsBigEndian();
  cloud.point_step = has_ring ? 20 : 16;  // ring padded to keep every point 4-byte aligned
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.assign(static_cast<std::size_t>(cloud.row_step), 0);
  bool dense = true;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t* p = &cloud.data[i * cloud.point_step];
    std::memcpy(p, &scan.xyzi[4 * i], 16);
    if (has_ring) std::memcpy(p + 16, &scan.ring[i], 2);
    dense = dense && std::isfinite(scan.xyzi[4 * i]) && std::isfinite(scan.xyzi[4 * i + 1]) &&
            std::isfinite(scan.xyzi[4 * i + 2]);
  }
  cloud.is_dense = dense;
  return cloud;
}

ros::Time rosTimeFromNs(std::int64_t stamp_ns) {
  constexpr std::int64_t kNs = 1000000000;
  require(stamp_ns >= 0 && stamp_ns / kNs <= std::numeric_limits<std::uint32_t>::max(),
          "stamp " + std::to_string(stamp_ns) + " ns is outside the range of ros::Time");
  return ros::Time(static_cast<std::uint32_t>(stamp_ns / kNs), static_cast<std::uint32_t>(stamp_ns % kNs));
}

std::int64_t nsFromRosTime(const ros::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000 + t.nsec;
}

geometry_msgs::TransformStamped transformMsg(const Eigen::Isometry3d& T_parent_child, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(T_parent_child);  // rotation(): nearest rotation
  t.header.frame_id = parent;
  t.header.stamp = stamp;
  t.child_frame_id = child;
  return t;
}

}  // namespace listereo::rosio
