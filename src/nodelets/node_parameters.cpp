#include "node_parameters.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "listereo/util/package_paths.h"
#include "node_schema.h"

namespace listereo::nodelets {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// The range as a message says it: "from 1 to 100", "> 0 and <= 86400".
std::string rangeWords(const util::options::Range& r) {
  return (r.min && r.max && !r.min_exclusive ? "from " : "") + r.text();
}

// Reads the given values into the report by the schema; an invalid value leaves the default and adds an error.
class Reader {
 public:
  Reader(const ParamValues& given, ParameterReport& report) : given_(given), report_(report) {}

  /// `check_range`: also the field's range (the pipeline's keys have theirs checked by PipelineOptions::problems).
  void read(const util::options::Field& f, bool check_range) {
    const auto it = given_.find(f.key);
    if (it == given_.end()) return;
    const ParamValue& v = it->second;
    const bool ranged = check_range && !f.range.empty();
    const std::string bounds = ranged ? " " + rangeWords(f.range) : "";
    const std::string note = ranged && !f.note.empty() ? " (" + f.note + ")" : "";
    std::visit([&](const auto& out) {
      using T = std::remove_pointer_t<std::decay_t<decltype(out)>>;
      if constexpr (std::is_same_v<T, bool>) {
        if (v.type == ParamValue::Type::kBool) *out = v.b;
        else error(f, v, "must be true or false");
      } else if constexpr (std::is_same_v<T, int>) {
        if (v.type == ParamValue::Type::kInt && (!ranged || f.range.contains(v.i))) *out = v.i;
        else error(f, v, "must be an integer" + bounds + note);
      } else if constexpr (std::is_same_v<T, double>) {
        const bool numeric = v.type == ParamValue::Type::kInt || v.type == ParamValue::Type::kDouble;
        const double x = v.type == ParamValue::Type::kInt ? v.i : v.d;
        const std::string unit = f.unit.empty() ? "" : " [" + f.unit + "]";
        if (numeric && std::isfinite(x) && (!ranged || f.range.contains(x))) *out = x;
        else error(f, v, (ranged ? "must be a number" + bounds : "must be a finite number") + unit + note);
      } else if constexpr (std::is_same_v<T, std::string>) {
        const bool text = v.type == ParamValue::Type::kString;
        if (text && (f.allowed.empty() || std::count(f.allowed.begin(), f.allowed.end(), v.s))) *out = v.s;
        else if (!f.allowed.empty()) error(f, v, "must be one of " + joined(f.allowed));
        else error(f, v, "must be a string");
      } else {
        // The node's fields are the parameter server's scalars: bool, int, double and string.
        throw std::logic_error("node parameter " + f.key + ": a type the parameter server does not hold");
      }
    }, f.ref);
  }

 private:
  void error(const util::options::Field& f, const ParamValue& v, const std::string& allowed) {
    report_.errors.push_back("~" + f.key + " = " + v.describe() + ": " + allowed);
  }

  const ParamValues& given_;
  ParameterReport& report_;
};

}  // namespace

ParamValue ParamValue::of(bool v) {
  ParamValue p;
  p.type = Type::kBool;
  p.b = v;
  return p;
}
ParamValue ParamValue::of(int v) {
  ParamValue p;
  p.type = Type::kInt;
  p.i = v;
  return p;
}
ParamValue ParamValue::of(double v) {
  ParamValue p;
  p.type = Type::kDouble;
  p.d = v;
  return p;
}
ParamValue ParamValue::of(const std::string& v) {
  ParamValue p;
  p.type = Type::kString;
  p.s = v;
  return p;
}

std::string ParamValue::describe() const {
  switch (type) {
    case Type::kBool: return b ? "true" : "false";
    case Type::kInt: return std::to_string(i);
    case Type::kDouble: return number(d);
    case Type::kString: return "\"" + s + "\" (a string)";
    case Type::kOther: break;
  }
  return s.empty() ? "a value of another type" : s;
}

std::string ParameterReport::errorText() const {
  std::string all;
  for (const std::string& e : errors) all += (all.empty() ? "" : "; ") + e;
  return all;
}

ParameterReport checkNodeParameters(const ParamValues& given, unsigned cores) {
  ParameterReport report;
  NodeParameters& p = report.values;
  Reader r(given, report);
  const util::options::Fields fields = nodeFields(p);
  {
    const util::options::Fields pipeline = pipelineFields(p.pipeline);
    for (const util::options::Field& f : fields.all()) r.read(f, /*check_range=*/!pipeline.find(f.key));
  }
  // No ~model: the shipped model of the package found at run time (package_paths.h: LISTEREO_SHARE_DIR, the
  // install space, ROS_PACKAGE_PATH), so a plain rosrun works from any folder, installed or in a devel space.
  if (p.model.empty()) {
    try {
      p.model = util::packageFile(kShippedModel);
    } catch (const std::exception& e) {
      report.errors.push_back("~model is not set and the shipped model was not found: " + std::string(e.what()));
    }
  }

  for (const std::string& e : p.pipeline.problems()) report.errors.push_back("~" + e);
  if (p.health.min_rate > p.health.max_rate)
    report.errors.push_back("~diagnostic_min_rate = " + number(p.health.min_rate) + " and ~diagnostic_max_rate = " +
                            number(p.health.max_rate) + " [Hz]: the minimum must not exceed the maximum");
  if (p.health.warn_drop_ratio > p.health.error_drop_ratio || p.health.warn_latency > p.health.error_latency)
    report.errors.push_back("~diagnostic_warn_* above ~diagnostic_error_*: a WARN threshold must not exceed its ERROR one");

  // More threads than cores only adds contention; tens of thousands hang the start-up.
  const int available = static_cast<int>(std::max(1u, cores));
  if (p.threads > available) {
    report.warnings.push_back("~threads = " + std::to_string(p.threads) + " is more than the " +
                              std::to_string(available) + " cores present: using " + std::to_string(available));
    p.threads = available;
  }
  if (p.adaptation_threads > available) {
    report.warnings.push_back("~adaptation_threads = " + std::to_string(p.adaptation_threads) + " is more than the " +
                              std::to_string(available) + " cores present: using " + std::to_string(available));
    p.adaptation_threads = available;
  }
  if (!p.adaptation_output.empty() && p.adaptation_output == p.model)
    report.errors.push_back("~adaptation_output = \"" + p.adaptation_output +
                            "\": is the model file; the adapted weights never overwrite it: give another file");
  if (p.online_adaptation && p.adaptation_output.empty())
    report.warnings.push_back("~online_adaptation is on and ~adaptation_output is empty: the adapted weights are "
                              "not saved");

  // Keys of other components in the private namespace: diagnostic_updater's period, and nested
  // names (image_transport plugins' own parameters).
  const std::vector<std::string> keys = fields.keys();
  const std::set<std::string> known(keys.begin(), keys.end());
  for (const auto& [name, value] : given) {
    if (known.count(name) || name == "diagnostic_period" || name.find('/') != std::string::npos) continue;
    report.warnings.push_back("unknown parameter ~" + name + " = " + value.describe() +
                              " is ignored (a typo? known: " +
                              joined(std::vector<std::string>(known.begin(), known.end())) + ")");
  }
  return report;
}

const std::vector<std::string>& runtimeParameterKeys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out;
    const NodeDefaults defaults;
    for (const auto& f : defaults.fields.all())
      if (f.runtime) out.push_back(f.key);
    return out;
  }();
  return keys;
}

ParameterReport checkReconfiguration(const ParamValues& running, const ParamValues& changes, unsigned cores) {
  ParamValues merged = running;
  std::vector<std::string> fixed;
  const std::vector<std::string>& runtime = runtimeParameterKeys();
  for (const auto& [name, value] : changes) {
    if (std::find(runtime.begin(), runtime.end(), name) == runtime.end())
      fixed.push_back("~" + name + " = " + value.describe() + ": cannot change while the node runs (run-time keys: " +
                      joined(runtime) + ")");
    else merged[name] = value;
  }
  ParameterReport report = checkNodeParameters(merged, cores);
  report.errors.insert(report.errors.begin(), fixed.begin(), fixed.end());
  return report;
}

}  // namespace listereo::nodelets
