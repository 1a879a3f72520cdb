#include "listereo/eval/baselines/sgbm_stereo.h"

#include <stdexcept>

#include <opencv2/calib3d.hpp>

#include "listereo/core/depth_conversions.h"

namespace listereo::eval {
namespace {

int openCvMode(SgbmMode m) {
  switch (m) {
    case SgbmMode::ThreeWay: return cv::StereoSGBM::MODE_SGBM_3WAY;
    case SgbmMode::FivePath: return cv::StereoSGBM::MODE_SGBM;
    case SgbmMode::FullHH: return cv::StereoSGBM::MODE_HH;
  }
  throw std::invalid_argument("sgbmStereo: unknown mode");
}

}  // namespace

SgbmOptions sgbmHhOptions() {
  SgbmOptions o;
  o.mode = SgbmMode::FullHH;
  o.num_disparities = 128;
  o.block_size = 5;
  o.p1_per_pixel = 8;
  o.p2_per_pixel = 32;
  o.disp12_max_diff = 1;
  o.uniqueness_ratio = 10;
  o.speckle_window = 100;
  o.speckle_range = 2;
  o.pre_filter_cap = 63;
  return o;
}

StereoResult sgbmStereo(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera,
                        const SgbmOptions& o) {
  if (left.empty() || left.size() != right.size() || left.type() != right.type() ||
      (left.type() != CV_8UC3 && left.type() != CV_8UC1))
    throw std::invalid_argument("sgbmStereo: expected two 8-bit images of the same size and type");
  const int area = left.channels() * o.block_size * o.block_size;
  auto sgbm = cv::StereoSGBM::create(0, o.num_disparities, o.block_size, o.p1_per_pixel * area,
                                     o.p2_per_pixel * area, o.disp12_max_diff, o.pre_filter_cap, o.uniqueness_ratio,
                                     o.speckle_window, o.speckle_range, openCvMode(o.mode));
  cv::Mat fixed;  // CV_16S, disparity * 16, negative = invalid
  sgbm->compute(left, right, fixed);
  StereoResult r;
  fixed.convertTo(r.disparity, CV_32FC1, 1.0 / 16);
  r.disparity.setTo(0, r.disparity <= 0);
  // OpenCV's disparity is x_left - x_right; ours excludes the principal-point offset.
  if (camera.doffs != 0) {
    const cv::Mat valid = r.disparity > 0;
    cv::subtract(r.disparity, static_cast<float>(camera.doffs), r.disparity, valid);
  }
  r.depth = disparityToDepth(r.disparity, camera.focalBaseline(), 0.5);
  cv::min(r.depth, o.max_depth, r.depth);
  return r;
}

}  // namespace listereo::eval
