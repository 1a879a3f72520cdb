// The classical baselines of listereo_core behind the DepthMethod interface.
#include <functional>
#include <stdexcept>

#include "listereo/core/ip_basic.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/eval/baselines/classical_fusion.h"
#include "listereo/eval/baselines/sgbm_stereo.h"
#include "listereo/eval/depth_method.h"

namespace listereo::eval {
namespace {

// The baselines differ only in one call: a function wrapper is enough.
class FunctionMethod : public DepthMethod {
 public:
  FunctionMethod(std::string name, std::string description, std::function<cv::Mat(const MethodInput&)> fn)
      : name_(std::move(name)), description_(std::move(description)), fn_(std::move(fn)) {}
  std::string name() const override { return name_; }
  std::string description() const override { return description_; }
  cv::Mat complete(const MethodInput& in) override { return fn_(in); }

 private:
  std::string name_, description_;
  std::function<cv::Mat(const MethodInput&)> fn_;
};

cv::Mat sgbmHh(const MethodInput& in) { return sgbmStereo(in.left, in.right, in.camera, sgbmHhOptions()).depth; }

struct BaselineSpec {
  const char* name;
  const char* description;
  std::function<cv::Mat(const MethodInput&)> fn;
};

const std::vector<BaselineSpec>& specs() {
  static const std::vector<BaselineSpec> s = {
      {"nearest", "LiDAR only: every pixel takes the depth of the nearest LiDAR pixel (the floor)",
       [](const MethodInput& in) { return nearestFill(in.sparse); }},
      {"ip_basic", "LiDAR only: IP-Basic fast (Ku et al. 2018), diamond dilation, bilateral blur, extrapolated to the top",
       [](const MethodInput& in) { return ipBasicComplete(in.sparse); }},
      {"ip_basic_noextrap", "LiDAR only: IP-Basic fast without extrapolation above the top LiDAR row",
       [](const MethodInput& in) {
         IpBasicOptions o;
         o.extrapolate = false;
         return ipBasicComplete(in.sparse, o);
       }},
      {"sgbm", "stereo only: OpenCV StereoSGBM 3-way, 192 disparities, 5x5 blocks, depth = f*B/d",
       [](const MethodInput& in) { return sgbmStereo(in.left, in.right, in.camera).depth; }},
      {"sgbm_hh", "stereo only: OpenCV StereoSGBM MODE_HH, 128 disparities, 5x5 blocks, P1 = 8*3*25, P2 = 32*3*25, "
                  "disp12MaxDiff 1, uniqueness 10, speckle 100/2, preFilterCap 63, depth = f*B/d capped at 100 m",
       [](const MethodInput& in) { return sgbmHh(in); }},
      {"fusion_range", "stereo + LiDAR, classical: sgbm_hh's depth where SGBM is valid and ip_basic's is beyond 30 m, "
                       "ip_basic elsewhere",
       [](const MethodInput& in) { return fusionRange(sgbmHh(in), ipBasicComplete(in.sparse)); }},
      {"fusion_disagree", "stereo + LiDAR, classical: sgbm_hh's depth where SGBM is valid, the pixel is more than 2 px "
                          "from the nearest input return and the two differ by more than 15 % of ip_basic's depth, "
                          "ip_basic elsewhere",
       [](const MethodInput& in) { return fusionDisagree(sgbmHh(in), ipBasicComplete(in.sparse), in.sparse); }},
  };
  return s;
}

}  // namespace

std::vector<std::string> baselineNames() {
  std::vector<std::string> n;
  for (const auto& s : specs()) n.push_back(s.name);
  return n;
}

std::unique_ptr<DepthMethod> makeBaseline(const std::string& name) {
  for (const auto& s : specs())
    if (name == s.name) return std::make_unique<FunctionMethod>(s.name, s.description, s.fn);
  std::string known;
  for (const auto& n : baselineNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown method '" + name + "' (built-in: " + known + ")");
}

}  // namespace listereo::eval
