#pragma once
/// @file The dense-depth node's parameters, ROS-free: their types, defaults and allowed values,
/// checked at start-up so that a wrong value is refused with its name, the value and what is
/// allowed instead of silently running with a default (parameter_server.h reads them from ROS).

#include <map>
#include <string>
#include <vector>

#include "listereo/core/pipeline_options.h"
#include "listereo/pipeline/pipeline_health.h"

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

/// The node's settings. Their names, defaults, units and ranges: nodeFields (node_schema.h).
/// The model the node runs without ~model, relative to the package folder (util/package_paths.h).
inline constexpr const char* kShippedModel = "models/listereo_lite.pt";

struct NodeParameters {
  std::string model;  ///< empty in ~model: packageFile(kShippedModel), resolved by checkNodeParameters
  std::string device = "auto";
  std::string precision = "auto";  ///< auto | float32 | bfloat16 (net/engine.h)
  int threads = 0;  ///< LibTorch intra-op threads, 0 = all cores; at most the cores present
  /// Projection, sync, anchoring, mask: the keys of config/pipeline.yaml, which listereo_train and
  /// listereo_eval read too (core/pipeline_options.h).
  PipelineOptions pipeline;
  std::string lidar_input = "cloud";  ///< cloud | sparse_depth
  std::string image_transport = "raw";
  double tf_timeout = 0.1;  ///< [s]
  bool static_extrinsic = true;
  int points_decimation = 2;
  double points_max_range = 80.0;  ///< [m]
  bool mask_saturated = false;  ///< NaN (not d_max) where the network's depth saturates
  /// NaN depth and disparity (no point) where the published confidence is below this; 0 = off, the default
  /// until the shipped model has a trained validity head (README, "Confidence")
  double min_confidence = kDefaultMinConfidence;
  /// The pipeline diagnostic (pipeline_health.h): rate, drop ratio and latency over a window of wall time.
  pipeline::HealthThresholds health;
  /// Online adaptation (train/online_adapter.h): self-supervised steps in a background thread.
  bool online_adaptation = false;
  int adaptation_period = 10;           ///< every n-th synced frame is taken for a step
  int adaptation_threads = 1;           ///< intra-op threads of the adapter thread; at most the cores present
  double adaptation_save_period = 300;  ///< [s] between saves of the adapted weights (and one at shutdown)
  std::string adaptation_output;        ///< the adapted weights' file; empty = not saved; never the model file
};

struct ParameterReport {
  NodeParameters values;              ///< the given values where valid, defaults elsewhere
  std::vector<std::string> errors;    ///< each names a parameter, its value and what is allowed
  std::vector<std::string> warnings;  ///< adjusted values (threads) and unknown keys
  bool ok() const { return errors.empty(); }
  std::string errorText() const;  ///< the errors joined by "; "
};

/// Checks `given` against the node's schema (nodeFields): types, allowed values, ranges, the pipeline's checks
/// (PipelineOptions::problems), threads bounded by `cores`, and a warning per unknown top-level key.
ParameterReport checkNodeParameters(const ParamValues& given, unsigned cores);

/// The keys that may change while the node runs (the schema's runtime() fields; dynamic_reconfigure,
/// cfg/ListereoNode.cfg): those
/// read per frame (anchoring, masks, projection ranges, the cloud's decimation and range) or per
/// diagnostic (its thresholds). The others (model, device, threads, sync, inputs, transport, tf)
/// build the node at start-up and stay fixed.
const std::vector<std::string>& runtimeParameterKeys();

/// A reconfiguration: `changes` over `running` (the values the node runs with), checked as a
/// whole by checkNodeParameters, so a new value meets the same checks as at start-up (min_range
/// below max_range included). A key of `changes` outside runtimeParameterKeys is an error too.
/// Not ok(): the node keeps `running`.
ParameterReport checkReconfiguration(const ParamValues& running, const ParamValues& changes, unsigned cores);

}  // namespace listereo::nodelets
