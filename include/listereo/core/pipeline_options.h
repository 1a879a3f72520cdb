#pragma once
/// @file The settings that decide what the network sees and what the node publishes, in one place.
///
/// The nodelet (from its private parameters), listereo_train, listereo_eval and the demo (from
/// config/pipeline.yaml) all fill one PipelineOptions, so that a figure measured offline is the
/// figure of the pipeline the vehicle runs: same projection ranges, same sync, same anchoring,
/// same mask above the scan. Every key is visited by forEachPipelineKey: one list of names for
/// every reader, one validate() for every source.

#include <string>
#include <type_traits>
#include <vector>

#include "listereo/core/confidence_threshold.h"
#include "listereo/core/lidar_anchoring.h"
#include "listereo/core/projection.h"
#include "listereo/core/scan_coverage.h"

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

/// Visits every key of config/pipeline.yaml with its name, a reference to its field and a
/// one-line description: `v(const char* key, T& field, const char* doc)` for T in bool, int, double
/// (const T& when `o` is const).
template <class Options, class Visitor>
void forEachPipelineKey(Options& o, Visitor&& v) {
  static_assert(std::is_same_v<std::remove_const_t<Options>, PipelineOptions>);
  v("min_range", o.projection.min_range, "[m] LiDAR returns closer than this are dropped (the ego vehicle, mount)");
  v("max_range", o.projection.max_range, "[m] LiDAR returns farther than this are dropped");
  v("min_depth", o.projection.min_depth, "[m] returns with a camera depth below this are behind the camera");
  v("approximate_sync", o.sync.approximate, "ApproximateTime (true) or ExactTime (false)");
  v("queue_size", o.sync.queue_size, "messages kept per input while waiting for a match");
  v("max_interval", o.sync.max_interval, "[s] largest stamp spread within one synced set (ApproximateTime)");
  v("lidar_anchoring", o.anchoring.enabled, "correct the network's depth towards the LiDAR returns");
  v("mask_above_scan", o.mask_above_scan.enabled, "no depth above the LiDAR's top ring");
  v("mask_above_scan_margin", o.mask_above_scan.margin, "[px] rows kept above the highest return");
  v("mask_above_scan_min_confidence", o.mask_above_scan.min_confidence,
    "with a validity head: no depth above the top ring where the confidence is below this (0 = off)");
}

/// Reads a YAML file of pipeline keys (config/pipeline.yaml). Absent keys keep their defaults;
/// a key of the wrong type or an unknown key is an error, as is an invalid combination.
/// @throws std::runtime_error naming the file, the key and the problem
PipelineOptions loadPipelineOptions(const std::string& yaml_path);

/// One line: "min_range=2.5 max_range=120 ..." (logs, reports).
std::string describe(const PipelineOptions& o);

}  // namespace listereo
