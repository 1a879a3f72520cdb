#include "listereo/sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "listereo/sim/random.h"
#include "parallel.h"

namespace listereo::sim {
namespace {

constexpr double kMinCos = 0.05;     // footprints at grazing angles are capped at 20 pixels' worth
constexpr double kVerticalWeight = 0.3;  // see footprint()

// Size on the surface of one pixel step along the image rows [m]. Stereo compares the views
// along rows, so that is the step that must not alias differently in the two images; the
// vertical step (long on the road ahead, where the rows are the same distance in both views)
// counts less, which keeps the road textured instead of blurring it with the isotropic bound.
inline double footprint(const Vec3& step_x, const Vec3& step_y, const Vec3& n, const Vec3& view) {
  const double nv = std::min(-kMinCos, -std::abs(n.dot(view)));  // < 0: facing the eye
  const double fx = (step_x - view * (n.dot(step_x) / nv)).norm();
  const double fy = (step_y - view * (n.dot(step_y) / nv)).norm();
  return std::max(fx, kVerticalWeight * fy);
}

inline std::uint8_t toByte(float value, float noise) {
  const float v = value * 255.f + noise + 0.5f;
  return static_cast<std::uint8_t>(std::min(255.f, std::max(0.f, v)));
}

// Three zero-mean noise values of standard deviation `sigma` from one hash: sums of two
// 10-bit uniforms (triangular), which is cheap and close enough to Gaussian for sensor noise.
inline void pixelNoise(std::uint64_t h, float sigma, float out[3]) {
  constexpr float kScale = 1.0f / 1024.f, kStd = 0.40824829f;  // std of U1 + U2 - 1
  for (int c = 0; c < 3; ++c) {
    const float u1 = static_cast<float>((h >> (20 * c)) & 1023u) * kScale;
    const float u2 = static_cast<float>((h >> (20 * c + 10)) & 1023u) * kScale;
    out[c] = (u1 + u2 - 1.0f + kScale) * (sigma / kStd);
  }
}

}  // namespace

void renderView(const SceneSnapshot& snapshot, const PinholeView& view, const RenderOptions& options, cv::Mat& image,
                cv::Mat* depth, cv::Mat* surface_class) {
  if (view.size.width <= 0 || view.size.height <= 0 || !(view.fx > 0) || !(view.fy > 0))
    throw std::invalid_argument("renderView: empty image size or non-positive focal length");
  image.create(view.size, CV_8UC3);
  if (depth) depth->create(view.size, CV_32FC1);
  if (surface_class) surface_class->create(view.size, CV_8UC1);
  const Eigen::Matrix3d R = view.T_world_cam.linear();
  const Vec3 origin = view.T_world_cam.translation();
  const Lighting& light = snapshot.scene().lighting;
  const double pixel_angle = 1.0 / view.fx;
  const auto sigma = static_cast<float>(options.noise_sigma);

  parallelFor(view.size.height, options.threads, [&](int r) {
    auto* px = image.ptr<std::uint8_t>(r);
    float* dp = depth ? depth->ptr<float>(r) : nullptr;
    std::uint8_t* cp = surface_class ? surface_class->ptr<std::uint8_t>(r) : nullptr;
    const Vec3 row_dir = R.col(1) * ((r - view.cy) / view.fy) + R.col(2);
    Ray ray;
    ray.origin = origin;
    Hit hit;
    int hint = -1;
    for (int c = 0; c < view.size.width; ++c) {
      // Camera ray with z_cam = 1: its parameter t is the depth.
      ray.dir = row_dir + R.col(0) * ((c - view.cx) / view.fx);
      const Vec3 unit = ray.dir * (1.0 / ray.dir.norm());
      Rgb colour;
      float d = 0.f;
      SurfaceClass cls = SurfaceClass::Sky;
      if (snapshot.cast(ray, 1e-3, options.max_depth, hit, hint)) {
        hint = hit.primitive;
        d = static_cast<float>(hit.t);
        // One pixel step at the hit's depth (t is the depth; the camera axes are unit).
        const double step = hit.t / view.fx;
        const double f = footprint(R.col(0) * step, R.col(1) * step, hit.normal, unit);
        const SurfaceSample surface = snapshot.surface(hit, f, true);
        cls = classify(surface);
        colour = light.shade(surface, hit.normal, unit);
      } else {
        colour = light.sky(unit, pixel_angle);
      }
      float noise[3] = {0, 0, 0};
      if (sigma > 0)
        pixelNoise(hashStep(options.noise_key ^ (static_cast<std::uint64_t>(r) * view.size.width + c)), sigma, noise);
      px[3 * c + 0] = toByte(colour.z(), noise[0]);  // BGR
      px[3 * c + 1] = toByte(colour.y(), noise[1]);
      px[3 * c + 2] = toByte(colour.x(), noise[2]);
      if (dp) dp[c] = d;
      if (cp) cp[c] = static_cast<std::uint8_t>(cls);
    }
  });
}

}  // namespace listereo::sim
