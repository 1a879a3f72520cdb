#pragma once
/// @file Core images (cv::Mat) to network inputs and back, writing into caller-owned buffers so
/// that a stream of frames reuses its memory.

#include <opencv2/core.hpp>
#include <torch/torch.h>

namespace listereo::net {

/// BGR CV_8UC3 -> RGB float in [-1, 1] (v / 127.5 - 1), into `out` [1, 3, H, W] (CPU, float),
/// which is (re)allocated only when its shape or memory format differs. `scratch` holds the float
/// HWC image. `channels_last`: `out` is NHWC, the image's own interleaved layout (one copy less).
/// @throws std::invalid_argument on another type or an empty image
void imageToTensor(const cv::Mat& bgr, cv::Mat& scratch, torch::Tensor& out, bool channels_last = false);

/// Sparse depth CV_32FC1 [m], 0 (or NaN) = no measurement -> IP-Basic inverted [1, 1, H, W]:
/// D_max - min(d, D_max) where d > 0, 0 elsewhere. `out` is reused as in imageToTensor.
void sparseDepthToTensor(const cv::Mat& depth, float d_max, torch::Tensor& out);

/// A [1, 1, H, W] or [H, W] float tensor (any device) into `out` CV_32FC1 HxW, reusing its memory.
void tensorToMat(const torch::Tensor& map, cv::Mat& out);

}  // namespace listereo::net
