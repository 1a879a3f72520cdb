#include "listereo/core/pipeline_options.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace listereo {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::vector<std::string> PipelineOptions::problems() const {
  std::vector<std::string> out;
  const auto& p = projection;
  if (!std::isfinite(p.min_range) || !(p.min_range >= 0))
    out.push_back("min_range = " + number(p.min_range) + " [m]: must be >= 0");
  if (!std::isfinite(p.max_range) || !(p.max_range > p.min_range))
    out.push_back("min_range = " + number(p.min_range) + " and max_range = " + number(p.max_range) +
                  " [m]: min_range must be less than max_range (every LiDAR return would be dropped)");
  if (!std::isfinite(p.min_depth) || !(p.min_depth > 0))
    out.push_back("min_depth = " + number(p.min_depth) + " [m]: must be > 0");
  if (sync.queue_size < 1 || sync.queue_size > kMaxQueueSize)
    out.push_back("queue_size = " + std::to_string(sync.queue_size) + ": must be 1 to " + std::to_string(kMaxQueueSize) +
                  " (messages kept per input: each holds an image or a scan of megabytes)");
  if (!std::isfinite(sync.max_interval) || !(sync.max_interval >= 0))
    out.push_back("max_interval = " + number(sync.max_interval) + " [s]: must be >= 0 (0 = unbounded)");
  if (mask_above_scan.margin < 0)
    out.push_back("mask_above_scan_margin = " + std::to_string(mask_above_scan.margin) + " [px]: must be >= 0");
  if (!(mask_above_scan.min_confidence >= 0 && mask_above_scan.min_confidence <= 1))
    out.push_back("mask_above_scan_min_confidence = " + number(mask_above_scan.min_confidence) +
                  ": must be 0 to 1 (a probability; 0 = off)");
  return out;
}

void PipelineOptions::validate() const {
  std::string all;
  for (const auto& p : problems()) all += (all.empty() ? "" : "; ") + p;
  if (!all.empty()) throw std::invalid_argument(all);
}

PipelineOptions loadPipelineOptions(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw std::runtime_error("pipeline options " + yaml_path + ": " + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw std::runtime_error("pipeline options " + yaml_path + ": not a map of keys");
  PipelineOptions o;
  std::set<std::string> known;
  forEachPipelineKey(o, [&](const char* key, auto& field, const char*) {
    known.insert(key);
    const YAML::Node n = root[key];
    if (!n) return;
    using T = std::decay_t<decltype(field)>;
    try {
      field = n.as<T>();
    } catch (const YAML::Exception&) {
      const char* type = std::is_same_v<T, bool> ? "true or false" : std::is_same_v<T, int> ? "an integer" : "a number";
      throw std::runtime_error("pipeline options " + yaml_path + ": " + key + " = '" + n.Scalar() + "' is not " + type);
    }
  });
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::runtime_error("pipeline options " + yaml_path + ": unknown key '" + key + "' (known: " + list + ")");
    }
  }
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("pipeline options " + yaml_path + ": " + e.what());
  }
  return o;
}

std::string describe(const PipelineOptions& o) {
  std::ostringstream s;
  s << std::boolalpha;
  forEachPipelineKey(o, [&](const char* key, const auto& field, const char*) {
    s << (s.tellp() > 0 ? " " : "") << key << "=" << field;
  });
  return s.str();
}

}  // namespace listereo
