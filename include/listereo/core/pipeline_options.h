#pragma once
/// @file The settings that decide what the network sees and what the node publishes, in one place.
///
/// The nodelet (from its private parameters), listereo_train, listereo_eval and the demo (from
/// config/pipeline.yaml) all fill one PipelineOptions, so that a figure measured offline is the
/// figure of the pipeline the vehicle runs: same projection ranges, same sync, same anchoring,
/// same mask above the scan. Every key is listed once, by pipelineFields: one schema for every
/// reader, one validate() for every source.

#include <string>
#include <vector>

#include "listereo/core/confidence_threshold.h"
#include "listereo/core/lidar_anchoring.h"
#include "listereo/core/projection.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/util/options.h"

namespace listereo {

/// Upper bound of SyncOptions::queue_size: 10 s of a 10 Hz sensor. Each kept message is an image or a
/// scan of megabytes, per input and per subscriber queue: 100 is about 1.5 GB at KITTI's size.
constexpr int kMaxQueueSize = 100;

/// How the five inputs are matched in time (message_filters, as image_pipeline); the ROS layer's
/// SyncPolicy is built from it.
struct SyncOptions {
  bool approximate = true;   ///< ApproximateTime; false: ExactTime (identical stamps)
  int queue_size = 10;       ///< messages kept per input while waiting for a match, 1 to kMaxQueueSize
  double max_interval = 0.05;  ///< [s] ApproximateTime: largest stamp spread of one set; 0 = unbounded
};

struct PipelineOptions {
  ProjectionOptions projection = defaultProjection();
  SyncOptions sync;
  LidarAnchoringOptions anchoring;  ///< only `enabled` is a key; the scales are the model's (docs/network.md)
  /// Off by default: the fill fusion extends the LiDAR fills above the top ring, which scores better than no depth
  /// there (docs/experiments.md, "Fill fusion with the exact fills").
  AboveScanMaskOptions mask_above_scan{false, 2, 64, kDefaultAboveScanMinConfidence};

  /// The node's defaults: returns within 2.5 m (the ego vehicle, the mount) are dropped.
  static ProjectionOptions defaultProjection() {
    ProjectionOptions p;
    p.min_range = 2.5;
    return p;
  }
  /// Every invalid value or combination, each naming the keys, their values and what is allowed.
  std::vector<std::string> problems() const;
  /// @throws std::invalid_argument with problems(), "; "-separated, when there are any
  void validate() const;
};

/// The keys of config/pipeline.yaml, referring to `o`'s fields: name, type, default (`o`'s value),
/// unit, range and doc. The node's parameters (src/nodelets/node_schema.h), listereo_train's
/// config and this file's loader all list these; config/pipeline.yaml is rendered from them.
util::options::Fields pipelineFields(PipelineOptions& o);

/// Reads a YAML file of pipeline keys (config/pipeline.yaml) with options::readYaml. Absent keys keep
/// their defaults; a key of the wrong type or an unknown key is an error, as is a value outside its
/// range or an invalid combination.
/// @throws std::runtime_error naming the file, the key and the problem
PipelineOptions loadPipelineOptions(const std::string& yaml_path);

/// One line: "min_range=2.5 max_range=120 ..." (logs, reports).
std::string describe(const PipelineOptions& o);

}  // namespace listereo
