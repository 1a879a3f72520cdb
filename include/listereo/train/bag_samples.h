#pragma once
/// @file Training and validation samples from bags: frames from the project's bag reader
/// (rosio::BagFrameReader, the nodelet's sync rules), sparse depth from core's projection, stored
/// in the decoded-sample cache. A bag is decoded only when its cache is missing or stale: the
/// cache key holds the bag's identity (path, size, mtime) and every reader and projection setting.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "listereo/data/sample_set.h"
#include "listereo/train/train_config.h"

namespace listereo::train {

enum class BagRole {
  kTraining,    ///< ground truth kept only in supervised mode (gt_topic); frames without it then skipped
  kValidation,  ///< ground truth from val_gt_topic kept where present
  kSelfSupervisedTraining,  ///< self_supervised_bags: no ground truth read, every frame kept
};

struct BagSamples {
  data::SampleSet samples;
  std::string description;  ///< "a.bag (120 frames), b.bag (80 frames, x3)": describeBags
};

/// Each bag once, in first-seen order, with its frames and how often the list repeats it (a
/// training list oversamples a small real bag by naming it many times): "a.bag (1 frame, x40),
/// b.bag (80 frames)". `bags` holds (file name, frames) per listed bag.
std::string describeBags(const std::vector<std::pair<std::string, std::size_t>>& bags);

/// The cache key of one bag: its identity and the settings that change its samples.
/// @throws std::runtime_error when the bag does not exist
std::string bagCacheKey(const std::string& bag, const TrainConfig& config, BagRole role);

/// Opens (or builds) the cache of each bag in `<cache_dir or output_dir/cache>/`.
/// @param stop_requested polled per frame while a bag is decoded: true aborts with an exception
///        (the incomplete cache is removed)
/// @throws std::runtime_error naming the bag when it cannot be read, lacks the configured topics
///         or yields no synchronized frames (or none with ground truth in supervised mode)
BagSamples loadBagSamples(const std::vector<std::string>& bags, const TrainConfig& config, BagRole role,
                          std::ostream& out, const std::function<bool()>& stop_requested);

/// The same, appending to `into` (its samples and description).
void addBagSamples(BagSamples& into, const std::vector<std::string>& bags, const TrainConfig& config, BagRole role,
                   std::ostream& out, const std::function<bool()>& stop_requested);

}  // namespace listereo::train
