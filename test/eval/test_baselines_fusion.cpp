// The classical fusions of #33 (fusion_range, fusion_disagree): each rule on a constructed case.
#include <gtest/gtest.h>

#include <random>

#include <opencv2/imgproc.hpp>

#include "listereo/core/ip_basic.h"
#include "listereo/eval/baselines/classical_fusion.h"
#include "listereo/eval/baselines/sgbm_stereo.h"
#include "listereo/eval/depth_method.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

cv::Mat filled(cv::Size size, float depth) { return cv::Mat(size, CV_32FC1, cv::Scalar(depth)); }

bool sameImage(const cv::Mat& a, const cv::Mat& b) { return a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0; }

}  // namespace

TEST(FusionRange, StereoOnlyWhereItIsValidAndIpBasicIsBeyond30m) {
  cv::Mat sgbm = filled({4, 1}, 40.f), ip = filled({4, 1}, 0.f);
  ip.at<float>(0, 0) = 35.f;   // far, SGBM valid: SGBM
  ip.at<float>(0, 1) = 25.f;   // near: IP-Basic
  ip.at<float>(0, 2) = 30.f;   // at 30 m, not beyond it: IP-Basic
  ip.at<float>(0, 3) = 50.f;   // far, but SGBM has no depth: IP-Basic
  sgbm.at<float>(0, 3) = 0.f;
  const cv::Mat f = fusionRange(sgbm, ip);
  EXPECT_FLOAT_EQ(f.at<float>(0, 0), 40.f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 1), 25.f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 2), 30.f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 3), 50.f);
}

TEST(FusionDisagree, StereoOnlyFarFromAReturnAndWhereTheTwoDisagreeByMoreThan15Percent) {
  const cv::Size size(20, 20);
  cv::Mat sparse = filled(size, 0.f), ip = filled(size, 10.f), sgbm = filled(size, 20.f);
  sparse.at<float>(10, 10) = 10.f;  // the one return
  sgbm.at<float>(15, 3) = 11.f;     // 10 % off IP-Basic, far from the return: IP-Basic
  sgbm.at<float>(16, 3) = 11.6f;    // 16 % off: SGBM
  sgbm.at<float>(17, 3) = 0.f;      // SGBM invalid: IP-Basic
  const cv::Mat f = fusionDisagree(sgbm, ip, sparse);
  EXPECT_FLOAT_EQ(f.at<float>(10, 10), 10.f);  // at the return
  EXPECT_FLOAT_EQ(f.at<float>(10, 11), 10.f);  // 1 px
  EXPECT_FLOAT_EQ(f.at<float>(10, 12), 10.f);  // 2 px: not more than 2
  EXPECT_FLOAT_EQ(f.at<float>(12, 10), 10.f);  // 2 px down
  EXPECT_FLOAT_EQ(f.at<float>(11, 12), 20.f);  // sqrt(5) = 2.24 px
  EXPECT_FLOAT_EQ(f.at<float>(10, 13), 20.f);  // 3 px
  EXPECT_FLOAT_EQ(f.at<float>(15, 3), 10.f);
  EXPECT_FLOAT_EQ(f.at<float>(16, 3), 11.6f);
  EXPECT_FLOAT_EQ(f.at<float>(17, 3), 10.f);
  // Without any return every pixel is far from one: the disagreement alone decides.
  cv::Mat expected = f.clone();
  expected.setTo(20.f, sgbm == 20.f);
  EXPECT_TRUE(sameImage(fusionDisagree(sgbm, ip, filled(size, 0.f)), expected));
}

TEST(FusionDisagree, TheDisagreementIsAShareOfIpBasicsDepth) {
  // 15 % of IP-Basic's 100 m is 15 m: SGBM at 114 m stays IP-Basic, at 116 m it is taken; a share of SGBM's
  // depth (17.1 m of 114) or an absolute 15 % of 1 m would decide otherwise.
  cv::Mat sgbm = filled({2, 1}, 114.f), ip = filled({2, 1}, 100.f), sparse = filled({2, 1}, 0.f);
  sgbm.at<float>(0, 1) = 116.f;
  const cv::Mat f = fusionDisagree(sgbm, ip, sparse);
  EXPECT_FLOAT_EQ(f.at<float>(0, 0), 100.f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 1), 116.f);
  cv::Mat near = filled({1, 1}, 86.f);  // 14 m nearer than IP-Basic's 100 m: within 15 %
  EXPECT_FLOAT_EQ(fusionDisagree(near, filled({1, 1}, 100.f), filled({1, 1}, 0.f)).at<float>(0, 0), 100.f);
}

TEST(ClassicalFusionMethods, GetTheMethodInputAndCombineSgbmHhWithIpBasic) {
  // A textured pair shifted by 16 px and a sparse input whose depth disagrees with the stereo: the methods'
  // output is the rule applied to sgbm_hh and ip_basic of that same input.
  std::mt19937 rng(3);
  cv::Mat tex(96, 240, CV_8UC1);
  for (auto it = tex.begin<uchar>(); it != tex.end<uchar>(); ++it) *it = static_cast<uchar>(rng() % 256);
  cv::Mat left, right = cv::Mat::zeros(96, 240, CV_8UC3);
  cv::cvtColor(tex, left, cv::COLOR_GRAY2BGR);
  left(cv::Rect(16, 0, 224, 96)).copyTo(right(cv::Rect(0, 0, 224, 96)));
  StereoCamera camera;
  camera.fx = camera.fy = 500;
  camera.baseline = 1.2;  // 37.5 m at 16 px
  camera.size = left.size();
  cv::Mat sparse = filled(left.size(), 0.f);
  for (int r = 0; r < sparse.rows; r += 8)
    for (int c = 0; c < sparse.cols; c += 8) sparse.at<float>(r, c) = 31.f;
  const MethodInput in{left, right, sparse, camera};
  const cv::Mat sgbm = sgbmStereo(left, right, camera, sgbmHhOptions()).depth, ip = ipBasicComplete(sparse);
  const cv::Mat range = makeBaseline("fusion_range")->complete(in), disagree = makeBaseline("fusion_disagree")->complete(in);
  EXPECT_TRUE(sameImage(makeBaseline("sgbm_hh")->complete(in), sgbm));
  EXPECT_TRUE(sameImage(range, fusionRange(sgbm, ip)));
  EXPECT_TRUE(sameImage(disagree, fusionDisagree(sgbm, ip, sparse)));
  // Both rules took the stereo somewhere and IP-Basic elsewhere (the case is not degenerate).
  for (const cv::Mat* f : {&range, &disagree}) {
    EXPECT_GT(cv::countNonZero((*f == sgbm) & (sgbm != ip)), 1000);
    EXPECT_GT(cv::countNonZero((*f == ip) & (sgbm != ip)), 100);
  }
}
