#include "output_messages.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <sensor_msgs/image_encodings.h>

#include "listereo/core/depth_conversions.h"

namespace listereo::nodelets {
namespace {

void fillFloatImage(const cv::Mat& image, const std_msgs::Header& header, sensor_msgs::Image& msg) {
  if (image.type() != CV_32FC1) throw std::invalid_argument("expected a CV_32FC1 image");
  msg.header = header;
  msg.height = image.rows;
  msg.width = image.cols;
  msg.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
  msg.is_bigendian = 0;
  msg.step = image.cols * sizeof(float);
  msg.data.resize(static_cast<std::size_t>(msg.step) * image.rows);
  for (int r = 0; r < image.rows; ++r) std::memcpy(&msg.data[r * msg.step], image.ptr(r), msg.step);
}

}  // namespace

sensor_msgs::Image floatImageMsg(const cv::Mat& image, const std_msgs::Header& header) {
  sensor_msgs::Image msg;
  fillFloatImage(image, header, msg);
  return msg;
}

stereo_msgs::DisparityImage disparityMsg(const cv::Mat& disparity, const StereoCamera& camera, double max_disparity,
                                         const std_msgs::Header& header) {
  stereo_msgs::DisparityImage msg;
  msg.header = header;
  cv::Mat d = disparity.clone();
  cv::patchNaNs(d, -1.0);
  fillFloatImage(d, header, msg.image);
  msg.f = static_cast<float>(camera.fx);
  msg.T = static_cast<float>(camera.baseline);
  msg.min_disparity = 0.f;
  msg.max_disparity = static_cast<float>(max_disparity);
  msg.delta_d = 1.f / 16;
  msg.valid_window.x_offset = 0;
  msg.valid_window.y_offset = 0;
  msg.valid_window.width = disparity.cols;
  msg.valid_window.height = disparity.rows;
  return msg;
}

sensor_msgs::PointCloud2 pointsMsg(const cv::Mat& depth, const cv::Mat& bgr, const StereoCamera& camera,
                                   int decimation, double max_depth, const std_msgs::Header& header) {
  const OrganizedCloud cloud = backProject(depth, bgr, camera, decimation, static_cast<float>(max_depth));
  sensor_msgs::PointCloud2 msg;
  msg.header = header;
  msg.height = cloud.height;
  msg.width = cloud.width;
  const char* names[] = {"x", "y", "z", "rgb"};
  for (int i = 0; i < 4; ++i) {
    sensor_msgs::PointField f;
    f.name = names[i];
    f.offset = 4 * i;
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    msg.fields.push_back(f);
  }
  msg.is_bigendian = false;
  msg.point_step = 16;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = false;  // NaN points keep the cloud organized
  msg.data.resize(static_cast<std::size_t>(msg.row_step) * msg.height);
  std::uint8_t* out = msg.data.data();
  for (const PointXYZRGB& p : cloud.points) {
    const std::uint32_t rgb = (std::uint32_t(p.r) << 16) | (std::uint32_t(p.g) << 8) | p.b;
    std::memcpy(out, &p.x, 4);
    std::memcpy(out + 4, &p.y, 4);
    std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &rgb, 4);
    out += 16;
  }
  return msg;
}

}  // namespace listereo::nodelets
