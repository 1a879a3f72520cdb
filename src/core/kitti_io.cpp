#include "listereo/core/kitti_io.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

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
  if (!cv::imwrite(path, raw)) throw std::runtime_error("cannot write " + std::string(what) + " PNG " + path);
}

}  // namespace

LidarScan readVelodyneBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("cannot open Velodyne scan " + path);
  const std::streamoff bytes = in.tellg();
  constexpr std::streamoff kPointBytes = 4 * sizeof(float);
  if (bytes % kPointBytes != 0)
    throw std::runtime_error(path + ": size " + std::to_string(bytes) +
                             " bytes is not a multiple of 16 (x, y, z, reflectance float32): truncated or not a KITTI .bin");
  LidarScan scan;
  scan.xyzi.resize(static_cast<std::size_t>(bytes / sizeof(float)));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(scan.xyzi.data()), bytes))
    throw std::runtime_error("cannot read Velodyne scan " + path);
  return scan;
}

void writeVelodyneBin(const std::string& path, const LidarScan& scan) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(scan.xyzi.data()),
            static_cast<std::streamsize>(scan.xyzi.size() * sizeof(float)));
  if (!out) throw std::runtime_error("cannot write Velodyne scan " + path);
}

cv::Mat readDepthPng(const std::string& path) { return readPng16(path, "depth"); }
void writeDepthPng(const std::string& path, const cv::Mat& depth) { writePng16(path, depth, "depth"); }
cv::Mat readDisparityPng(const std::string& path) { return readPng16(path, "disparity"); }
void writeDisparityPng(const std::string& path, const cv::Mat& disparity) {
  writePng16(path, disparity, "disparity");
}

}  // namespace listereo
