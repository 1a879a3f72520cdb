#include "listereo/core/pipeline_options.h"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace listereo {
namespace {

template <class T>
void require(bool ok, const char* key, T value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream s;
  s << std::boolalpha << key << " = " << value << " is not allowed: " << allowed;
  throw std::invalid_argument(s.str());
}

}  // namespace

void PipelineOptions::validate() const {
  const auto& p = projection;
  require(std::isfinite(p.min_range) && p.min_range >= 0, "min_range", p.min_range, "a finite range >= 0 [m]");
  require(std::isfinite(p.max_range) && p.max_range > p.min_range, "max_range", p.max_range,
          "a finite range > min_range = " + std::to_string(p.min_range) + " [m]");
  require(std::isfinite(p.min_depth) && p.min_depth > 0, "min_depth", p.min_depth, "a finite depth > 0 [m]");
  require(sync.queue_size >= 1, "queue_size", sync.queue_size, "an integer >= 1");
  require(std::isfinite(sync.max_interval) && sync.max_interval >= 0, "max_interval", sync.max_interval,
          "a finite duration >= 0 [s] (0 = unbounded)");
  require(mask_above_scan.margin >= 0, "mask_above_scan_margin", mask_above_scan.margin, "an integer >= 0 [px]");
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
