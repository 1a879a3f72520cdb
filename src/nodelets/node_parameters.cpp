#include "node_parameters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "listereo/core/package_paths.h"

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

// Reads one key at a time into the report; an invalid value leaves the default and adds an error.
class Reader {
 public:
  Reader(const ParamValues& given, ParameterReport& report) : given_(given), report_(report) {}

  void boolean(const std::string& name, bool& out) {
    if (const ParamValue* v = find(name)) {
      if (v->type == ParamValue::Type::kBool) out = v->b;
      else error(name, *v, "must be true or false");
    }
  }
  void integer(const std::string& name, int& out, int min, const std::string& note = "") {
    if (const ParamValue* v = find(name)) {
      if (v->type == ParamValue::Type::kInt && v->i >= min) out = v->i;
      else if (min == std::numeric_limits<int>::min()) error(name, *v, "must be an integer");
      else error(name, *v, "must be an integer >= " + std::to_string(min) + note);
    }
  }
  /// `positive`: > 0, otherwise any finite value (range checks of the pipeline keys come later);
  /// at most `max` (durations: ros::Duration throws beyond 2^31 s, outside any check).
  void real(const std::string& name, double& out, bool positive, const std::string& unit,
            double max = std::numeric_limits<double>::max()) {
    if (const ParamValue* v = find(name)) {
      const bool numeric = v->type == ParamValue::Type::kInt || v->type == ParamValue::Type::kDouble;
      const double x = v->type == ParamValue::Type::kInt ? v->i : v->d;
      const std::string bound = max < std::numeric_limits<double>::max() ? " and <= " + number(max) : "";
      if (numeric && std::isfinite(x) && (!positive || x > 0) && x <= max) out = x;
      else error(name, *v, std::string(positive ? "must be a number > 0" : "must be a finite number") + bound + unit);
    }
  }
  void text(const std::string& name, std::string& out) {
    if (const ParamValue* v = find(name)) {
      if (v->type == ParamValue::Type::kString) out = v->s;
      else error(name, *v, "must be a string");
    }
  }
  void choice(const std::string& name, std::string& out, const std::vector<std::string>& allowed) {
    if (const ParamValue* v = find(name)) {
      bool ok = false;
      for (const auto& a : allowed) ok = ok || (v->type == ParamValue::Type::kString && v->s == a);
      if (ok) out = v->s;
      else error(name, *v, "must be one of " + joined(allowed));
    }
  }
  const std::set<std::string>& known() const { return known_; }

 private:
  const ParamValue* find(const std::string& name) {
    known_.insert(name);
    const auto it = given_.find(name);
    return it == given_.end() ? nullptr : &it->second;
  }
  void error(const std::string& name, const ParamValue& v, const std::string& allowed) {
    report_.errors.push_back("~" + name + " = " + v.describe() + ": " + allowed);
  }

  const ParamValues& given_;
  ParameterReport& report_;
  std::set<std::string> known_;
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

// [s]: a lookup that waits longer than a minute for a transform has lost the frame long before.
constexpr double kMaxTfTimeout = 60.0;
// [s]: every other duration; a day is beyond any use and far inside ros::Duration's 2^31 s.
constexpr double kMaxDuration = 86400.0;

ParameterReport checkNodeParameters(const ParamValues& given, unsigned cores) {
  ParameterReport report;
  NodeParameters& p = report.values;
  Reader r(given, report);
  constexpr int kAnyInt = std::numeric_limits<int>::min();
  r.text("model", p.model);
  // No ~model: the shipped model of the package found at run time (package_paths.h: LISTEREO_SHARE_DIR, the
  // install space, ROS_PACKAGE_PATH), so a plain rosrun works from any folder, installed or in a devel space.
  if (p.model.empty()) {
    try {
      p.model = packageFile(kShippedModel);
    } catch (const std::exception& e) {
      report.errors.push_back("~model is not set and the shipped model was not found: " + std::string(e.what()));
    }
  }
  r.text("device", p.device);
  r.choice("precision", p.precision, {"auto", "float32", "bfloat16"});
  r.integer("threads", p.threads, 0, " (0 = all cores)");
  // Types here; the ranges and their combinations are the pipeline's own checks, below.
  forEachPipelineKey(p.pipeline, [&](const char* key, auto& field, const char*) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, bool>) r.boolean(key, field);
    else if constexpr (std::is_same_v<T, int>) r.integer(key, field, kAnyInt);
    else r.real(key, field, false, "");
  });
  r.choice("lidar_input", p.lidar_input, {"cloud", "sparse_depth"});
  r.text("image_transport", p.image_transport);
  r.real("tf_timeout", p.tf_timeout, false, " [s]", kMaxTfTimeout);
  r.boolean("static_extrinsic", p.static_extrinsic);
  r.integer("points_decimation", p.points_decimation, 1, " (1 = every pixel)");
  r.real("points_max_range", p.points_max_range, true, " [m]");
  r.boolean("mask_saturated", p.mask_saturated);
  r.real("min_confidence", p.min_confidence, false, " (0 = off)", 1.0);
  r.real("diagnostic_min_rate", p.health.min_rate, true, " [Hz]");
  r.real("diagnostic_max_rate", p.health.max_rate, true, " [Hz]");
  r.real("diagnostic_warn_drop_ratio", p.health.warn_drop_ratio, true, "");
  r.real("diagnostic_error_drop_ratio", p.health.error_drop_ratio, true, "");
  r.real("diagnostic_warn_latency", p.health.warn_latency, true, " [s]", kMaxDuration);
  r.real("diagnostic_error_latency", p.health.error_latency, true, " [s]", kMaxDuration);
  r.real("diagnostic_window", p.health.window, true, " [s]", kMaxDuration);
  r.boolean("online_adaptation", p.online_adaptation);
  r.integer("adaptation_period", p.adaptation_period, 1, " (1 = every synced frame)");
  r.integer("adaptation_threads", p.adaptation_threads, 1);
  r.real("adaptation_save_period", p.adaptation_save_period, true, " [s]", kMaxDuration);
  r.text("adaptation_output", p.adaptation_output);

  for (const std::string& e : p.pipeline.problems()) report.errors.push_back("~" + e);
  if (p.tf_timeout < 0) report.errors.push_back("~tf_timeout = " + number(p.tf_timeout) + " [s]: must be >= 0");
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
  for (const auto& [name, value] : given) {
    if (r.known().count(name) || name == "diagnostic_period" || name.find('/') != std::string::npos) continue;
    report.warnings.push_back("unknown parameter ~" + name + " = " + value.describe() +
                              " is ignored (a typo? known: " +
                              joined(std::vector<std::string>(r.known().begin(), r.known().end())) + ")");
  }
  return report;
}

const std::vector<std::string>& runtimeParameterKeys() {
  static const std::vector<std::string> keys = {
      "lidar_anchoring",     "mask_above_scan",     "mask_above_scan_margin",     "mask_above_scan_min_confidence", "mask_saturated", "min_confidence",
      "points_decimation",   "points_max_range",    "min_range",                  "max_range",
      "min_depth",           "diagnostic_window",   "diagnostic_min_rate",        "diagnostic_max_rate",
      "diagnostic_warn_drop_ratio", "diagnostic_error_drop_ratio", "diagnostic_warn_latency",
      "diagnostic_error_latency"};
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
