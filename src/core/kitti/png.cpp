#include "listereo/core/kitti/png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "listereo/util/image_file.h"

namespace listereo {
namespace {

constexpr double kPngScale = 256.0;  // KITTI: value = quantity * 256

cv::Mat readPng16(const std::string& path, const char* what) {
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (raw.empty()) throw std::runtime_error("cannot read " + std::string(what) + " PNG " + path);
  if (raw.type() != CV_16UC1)
    throw std::runtime_error(path + ": a " + what + " PNG must be single-channel 16-bit, got " +
                             std::to_string(raw.elemSize1() * 8) + "-bit with " + std::to_string(raw.channels()) +
                             " channel(s)");
  cv::Mat out;
  raw.convertTo(out, CV_32FC1, 1.0 / kPngScale);
  return out;
}

void writePng16(const std::string& path, const cv::Mat& value, const char* what) {
  if (value.type() != CV_32FC1) throw std::invalid_argument(std::string("write ") + what + " PNG: expected CV_32FC1");
  cv::Mat raw(value.size(), CV_16UC1);
  for (int r = 0; r < value.rows; ++r) {
    const float* s = value.ptr<float>(r);
    auto* d = raw.ptr<std::uint16_t>(r);
    for (int c = 0; c < value.cols; ++c) {
      const double v = std::isfinite(s[c]) && s[c] > 0 ? std::round(s[c] * kPngScale) : 0.0;
      d[c] = static_cast<std::uint16_t>(std::min(v, 65535.0));
    }
  }
  util::writeImageFile(path, raw);
}

}  // namespace

cv::Mat readDepthPng(const std::string& path) { return readPng16(path, "depth"); }
void writeDepthPng(const std::string& path, const cv::Mat& depth) { writePng16(path, depth, "depth"); }
cv::Mat readDisparityPng(const std::string& path) { return readPng16(path, "disparity"); }
void writeDisparityPng(const std::string& path, const cv::Mat& disparity) {
  writePng16(path, disparity, "disparity");
}

cv::Mat readColorPng(const std::string& path, const cv::Size& expected, const std::string& size_source) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read image " + path);
  if (!expected.empty() && img.size() != expected)
    throw std::runtime_error(path + " is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " but " +
                             size_source + " says " + std::to_string(expected.width) + "x" +
                             std::to_string(expected.height));
  return img;
}

void writeColorPng(const std::string& path, const cv::Mat& image) { util::writeImageFile(path, image); }

}  // namespace listereo
