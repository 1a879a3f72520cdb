#pragma once
/// @file Validation of the model being trained on held-out samples, with listereo_eval's
/// protocols (eval::Evaluator): KITTI metrics against the ground truth where a frame has one,
/// else against a fixed 20 % of its LiDAR pixels withheld from the input (held-out LiDAR).
/// Inference runs through net::Engine, the nodelet's path, on whole frames.

#include <string>
#include <vector>

#include "listereo/data/sample_set.h"
#include "listereo/net/listereo_net.h"
#include "listereo/train/training_log.h"

namespace listereo::train {

struct ValidationOptions {
  std::size_t max_frames = 0;          ///< 0 = every sample
  std::vector<std::string> baselines;  ///< eval baselines scored alongside (e.g. "ip_basic")
  std::string device = "cpu";
  int threads = 0;
};

/// Scores `model` (and the baselines) on `samples`; the model is left in train mode. Where a sample's ground
/// truth marks no surface (+Inf, sky), each record also holds the share of those pixels given a depth below
/// 30 m (ValidationRecord::no_surface_below_30m, #34).
/// @return one record per method ("listereo" first), step and epoch left 0 for the caller
/// @throws std::invalid_argument for an unknown baseline, std::runtime_error from inference
std::vector<ValidationRecord> validate(net::LiStereoNet& model, const data::SampleSet& samples,
                                       const ValidationOptions& options);

}  // namespace listereo::train
