#pragma once
/// @file The dense-depth node's parameters, ROS-free: their types, defaults and allowed values,
/// checked at start-up so that a wrong value is refused with its name, the value and what is
/// allowed instead of silently running with a default (parameter_server.h reads them from ROS).

#include <map>
#include <string>
#include <vector>

namespace listereo::nodelets {

/// A value as the parameter server holds it (XmlRpc's scalar types).
struct ParamValue {
  enum class Type { kBool, kInt, kDouble, kString, kOther };
  Type type = Type::kOther;
  bool b = false;
  int i = 0;
  double d = 0;
  std::string s;  ///< kString: the text; kOther: a description ("a list", "a dictionary")

  static ParamValue of(bool v);
  static ParamValue of(int v);
  static ParamValue of(double v);
  static ParamValue of(const std::string& v);
  static ParamValue of(const char* v) { return of(std::string(v)); }
  /// As it reads in a message: 10, 2.5, true, "abc" (a string).
  std::string describe() const;
};

/// Private parameter name (without "~") -> value.
using ParamValues = std::map<std::string, ParamValue>;

/// The node's settings; the defaults are those of config/listereo.yaml.
struct NodeParameters {
  std::string model;
  std::string device = "auto";
  int threads = 0;  ///< LibTorch intra-op threads, 0 = all cores; at most the cores present
  bool lidar_anchoring = true;
  double min_range = 2.5, max_range = 120.0;  ///< [m]
  bool mask_above_scan = true;
  int mask_above_scan_margin = 2;  ///< [px]
  std::string lidar_input = "cloud";  ///< cloud | sparse_depth
  bool approximate_sync = true;
  int queue_size = 10;
  double max_interval = 0.05;  ///< [s], 0 = unbounded
  std::string image_transport = "raw";
  double tf_timeout = 0.1;  ///< [s]
  bool static_extrinsic = true;
  int points_decimation = 2;
  double points_max_range = 80.0;  ///< [m]
  double diagnostic_min_rate = 1.0, diagnostic_max_rate = 20.0;  ///< [Hz]
};

struct ParameterReport {
  NodeParameters values;              ///< the given values where valid, defaults elsewhere
  std::vector<std::string> errors;    ///< each names a parameter, its value and what is allowed
  std::vector<std::string> warnings;  ///< adjusted values (threads) and unknown keys
  bool ok() const { return errors.empty(); }
};

/// The pipeline keys that eval and train read too, for the cross-field checks below.
struct PipelineRanges {
  double min_range = 2.5, max_range = 120.0;  ///< [m]
  int queue_size = 10;
  double max_interval = 0.05;  ///< [s], 0 = unbounded
  int mask_above_scan_margin = 2;  ///< [px]
};

/// The checks of the pipeline keys in one place: min_range < max_range (both finite, >= 0),
/// queue_size >= 1, max_interval >= 0 (0 = unbounded), mask_above_scan_margin >= 0.
std::vector<std::string> pipelineRangeErrors(const PipelineRanges& r);

/// Checks `given` against the node's schema: types, enum values, ranges, the cross-field checks
/// (pipelineRangeErrors), threads bounded by `cores`, and a warning per unknown top-level key.
ParameterReport checkNodeParameters(const ParamValues& given, unsigned cores);

}  // namespace listereo::nodelets
