#include "listereo/sim/lidar_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "listereo/sim/random.h"
#include "parallel.h"

namespace listereo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kBlocks = 64;  // azimuth blocks handed to threads; output order does not depend on it

LidarModel make(const char* name, int beams, double el_max, double el_min, int steps, double max_range, double sigma) {
  LidarModel m;
  m.name = name;
  m.beams = beams;
  m.elevation_max_deg = el_max;
  m.elevation_min_deg = el_min;
  m.azimuth_steps = steps;
  m.max_range = max_range;
  m.range_sigma = sigma;
  return m;
}

}  // namespace

LidarModel LidarModel::hdl64() { return make("hdl64", 64, 2.0, -24.9, 4000, 120.0, 0.02); }
LidarModel LidarModel::hdl32() { return make("hdl32", 32, 10.67, -30.67, 2170, 100.0, 0.02); }
LidarModel LidarModel::vlp16() { return make("vlp16", 16, 15.0, -15.0, 1800, 100.0, 0.03); }

LidarModel LidarModel::preset(const std::string& name) {
  if (name == "hdl64") return hdl64();
  if (name == "hdl32") return hdl32();
  if (name == "vlp16") return vlp16();
  throw std::invalid_argument("unknown LiDAR preset \"" + name + "\" (choose hdl64, hdl32 or vlp16)");
}

double LidarModel::elevation(int ring) const {
  if (beams == 1) return elevation_max_deg * kDeg;
  return (elevation_min_deg + (elevation_max_deg - elevation_min_deg) * ring / (beams - 1)) * kDeg;
}

void LidarModel::validate() const {
  auto fail = [&](const std::string& what) { throw std::invalid_argument("LiDAR " + name + ": " + what); };
  if (beams < 1 || beams > 65535) fail("beams must be in [1, 65535], got " + std::to_string(beams));
  if (azimuth_steps < 1) fail("azimuth_steps must be positive, got " + std::to_string(azimuth_steps));
  if (!(elevation_max_deg >= elevation_min_deg) || elevation_max_deg >= 90 || elevation_min_deg <= -90)
    fail("elevations must satisfy -90 < min <= max < 90 deg");
  if (!(min_range >= 0) || !(max_range > min_range)) fail("ranges must satisfy 0 <= min_range < max_range");
  if (!(range_sigma >= 0)) fail("range_sigma must not be negative");
  if (!(dropout >= 0 && dropout < 1)) fail("dropout must be in [0, 1)");
}

LidarScan scanLidar(const SceneSnapshot& snapshot, const LidarModel& model, const Eigen::Isometry3d& T_world_lidar,
                    std::uint64_t noise_key, int threads) {
  model.validate();
  const Eigen::Matrix3d R = T_world_lidar.linear();
  const Vec3 origin = T_world_lidar.translation();
  std::vector<double> cos_el(model.beams), sin_el(model.beams);
  for (int k = 0; k < model.beams; ++k) {
    cos_el[k] = std::cos(model.elevation(k));
    sin_el[k] = std::sin(model.elevation(k));
  }
  // Every firing has a slot (x, y, z, intensity; NaN x = no return) in a buffer that the calling
  // thread keeps between scans, so that a scan costs no allocation but its result.
  const int steps = model.azimuth_steps;
  const std::size_t firings = static_cast<std::size_t>(steps) * model.beams;
  thread_local std::vector<float> scratch;
  scratch.resize(4 * firings);
  float* const slots = scratch.data();  // the caller's buffer (a lambda would see its own thread's)
  parallelFor(kBlocks, threads, [&](int b) {
    const int j0 = static_cast<int>(static_cast<long long>(steps) * b / kBlocks);
    const int j1 = static_cast<int>(static_cast<long long>(steps) * (b + 1) / kBlocks);
    Ray ray;
    ray.origin = origin;
    Hit hit;
    // Per ring, the primitive hit at the previous azimuth step (0.09 deg away, usually the same).
    std::vector<int> hint(model.beams, -1);
    for (int j = j0; j < j1; ++j) {
      const double az = kPi - 2 * kPi * j / steps;  // from behind (-x), clockwise
      const double ca = std::cos(az), sa = std::sin(az);
      for (int k = 0; k < model.beams; ++k) {
        const std::size_t id = static_cast<std::size_t>(j) * model.beams + k;
        float* slot = &slots[4 * id];
        slot[0] = std::numeric_limits<float>::quiet_NaN();
        const Vec3 local(cos_el[k] * ca, cos_el[k] * sa, sin_el[k]);
        ray.dir = R * local;
        if (!snapshot.cast(ray, model.min_range, model.max_range, hit, hint[k])) {
          hint[k] = -1;
          continue;
        }
        hint[k] = hit.primitive;
        // One hash per firing, stepped for its four random numbers.
        std::uint64_t h = hashMix(noise_key, id);
        auto next = [&h] { return h = hashStep(h); };
        const SurfaceSample s = snapshot.surface(hit, 0.05, false);
        const double cos_i = std::abs(hit.normal.dot(ray.dir));
        const double rel = hit.t / model.max_range;
        // Lost returns: the sensor's base rate, glass, grazing incidence, weak far echoes.
        const double p_drop = model.dropout + s.lidar_dropout + 0.5 * std::max(0.0, 1.0 - cos_i / 0.1) +
                              0.25 * rel * rel * (1.0 - s.lidar_reflectivity);
        if (hashToUniform(next()) < p_drop) continue;
        const std::uint64_t n1 = next(), n2 = next(), n3 = next();
        const double range = hit.t + model.range_sigma * hashToNormal(n1, n2);
        if (range < model.min_range || range > model.max_range) continue;
        const double intensity = s.lidar_reflectivity * (0.35 + 0.65 * cos_i) + 0.02 * (hashToUniform(n3) - 0.5);
        slot[0] = static_cast<float>(local.x() * range);
        slot[1] = static_cast<float>(local.y() * range);
        slot[2] = static_cast<float>(local.z() * range);
        slot[3] = static_cast<float>(std::min(1.0, std::max(0.0, intensity)));
      }
    }
  });
  std::size_t n = 0;
  for (std::size_t id = 0; id < firings; ++id) n += !std::isnan(slots[4 * id]);
  LidarScan scan;
  scan.xyzi.resize(4 * n);
  scan.ring.resize(n);
  std::size_t out = 0;
  for (std::size_t id = 0; id < firings; ++id) {
    if (std::isnan(slots[4 * id])) continue;
    std::copy_n(&slots[4 * id], 4, &scan.xyzi[4 * out]);
    scan.ring[out++] = static_cast<std::uint16_t>(id % model.beams);
  }
  return scan;
}

}  // namespace listereo::sim
