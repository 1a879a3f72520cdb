#include "listereo/net/preprocessing.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace listereo::net {
namespace {

void ensureShape(torch::Tensor& t, std::initializer_list<int64_t> shape,
                 torch::MemoryFormat format = torch::MemoryFormat::Contiguous) {
  if (!t.defined() || t.sizes() != c10::IntArrayRef(shape) || !t.is_contiguous(format) || t.device() != torch::kCPU ||
      t.scalar_type() != torch::kFloat32)
    t = torch::empty(shape, torch::TensorOptions(torch::kFloat32).memory_format(format));
}

}  // namespace

void imageToTensor(const cv::Mat& bgr, cv::Mat& scratch, torch::Tensor& out, bool channels_last) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw std::invalid_argument("imageToTensor: expected a non-empty CV_8UC3 BGR image, got type " +
                                std::to_string(bgr.type()) + " of " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows));
  bgr.convertTo(scratch, CV_32FC3, 1.0 / 127.5, -1.0);
  if (channels_last) {
    ensureShape(out, {1, 3, bgr.rows, bgr.cols}, torch::MemoryFormat::ChannelsLast);
    cv::Mat rgb(bgr.rows, bgr.cols, CV_32FC3, out.data_ptr<float>());  // NHWC with N = 1 is an RGB HWC image
    cv::cvtColor(scratch, rgb, cv::COLOR_BGR2RGB);
    return;
  }
  ensureShape(out, {1, 3, bgr.rows, bgr.cols});
  const torch::Tensor hwc = torch::from_blob(scratch.data, {bgr.rows, bgr.cols, 3},
                                             {static_cast<int64_t>(scratch.step1()), 3, 1}, torch::kFloat32);
  for (int c = 0; c < 3; ++c) out[0][c].copy_(hwc.select(2, 2 - c));  // BGR -> RGB planes
}

void sparseDepthToTensor(const cv::Mat& depth, float d_max, torch::Tensor& out) {
  if (depth.empty() || depth.type() != CV_32FC1)
    throw std::invalid_argument("sparseDepthToTensor: expected a non-empty CV_32FC1 depth image [m], got type " +
                                std::to_string(depth.type()));
  ensureShape(out, {1, 1, depth.rows, depth.cols});
  float* dst = out.data_ptr<float>();
  for (int r = 0; r < depth.rows; ++r) {
    const float* src = depth.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) {
      const float d = src[c];  // NaN > 0 is false: NaN counts as no measurement
      *dst++ = d > 0.f ? d_max - std::min(d, d_max) : 0.f;
    }
  }
}

void tensorToMat(const torch::Tensor& map, cv::Mat& out) {
  const torch::Tensor m = map.dim() == 4 ? map[0][0] : map;
  if (m.dim() != 2) throw std::invalid_argument("tensorToMat: expected [1,1,H,W] or [H,W]");
  out.create(static_cast<int>(m.size(0)), static_cast<int>(m.size(1)), CV_32FC1);
  torch::from_blob(out.data, {m.size(0), m.size(1)}, {static_cast<int64_t>(out.step1()), 1}, torch::kFloat32)
      .copy_(m.to(torch::kFloat32));
}

}  // namespace listereo::net
