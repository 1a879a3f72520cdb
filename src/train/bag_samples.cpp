#include "listereo/train/bag_samples.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "listereo/data/sample_cache.h"
#include "listereo/data/training_sample.h"
#include "listereo/rosio/bag_frame_reader.h"

namespace listereo::train {
namespace {

namespace fs = std::filesystem;

// Bump when the way a frame becomes a sample changes: old caches are then rebuilt.
constexpr const char* kSampleFormat = "listereo-training-samples 3";  // 2: rings; 3: +Inf = no surface in gt

rosio::BagReaderOptions readerOptions(const TrainConfig& c, BagRole role) {
  rosio::BagReaderOptions o;
  o.topics.left_image = c.left_image_topic;
  o.topics.left_info = c.left_info_topic;
  o.topics.right_image = c.right_image_topic;
  o.topics.right_info = c.right_info_topic;
  o.topics.cloud = c.cloud_topic;
  o.topics.depth_sparse = c.sparse_depth_topic;
  o.topics.depth_gt = role == BagRole::kValidation ? c.val_gt_topic
                     : role == BagRole::kTraining   ? c.gt_topic
                                                    : "";  // "" = none
  o.lidar = c.lidar_input == "cloud"          ? rosio::LidarInput::kCloud
            : c.lidar_input == "sparse_depth" ? rosio::LidarInput::kSparseDepth
                                              : rosio::LidarInput::kAuto;
  o.sync = rosio::SyncPolicy::from(c.pipeline_options.sync);
  o.max_frames = static_cast<std::size_t>(c.max_frames);
  return o;
}

ProjectionOptions projectionOptions(const TrainConfig& c) { return c.pipeline_options.projection; }

}  // namespace

std::string bagCacheKey(const std::string& bag, const TrainConfig& c, BagRole role) {
  const rosio::BagReaderOptions o = readerOptions(c, role);
  const ProjectionOptions p = projectionOptions(c);
  std::ostringstream key;
  key.precision(17);
  key << kSampleFormat << "\n"
      << data::fileIdentity(bag) << "\n"
      << "topics " << o.topics.left_image << " " << o.topics.left_info << " " << o.topics.right_image << " "
      << o.topics.right_info << " " << o.topics.cloud << " " << o.topics.depth_sparse << " gt=" << o.topics.depth_gt
      << " tf=" << o.topics.tf_static << "\n"
      << "lidar_input " << c.lidar_input << " lidar_frame " << o.lidar_frame << "\n"
      << "sync approximate=" << o.sync.approximate << " queue=" << o.sync.queue_size
      << " max_interval=" << o.sync.max_interval << " attach=" << o.attach_tolerance << "\n"
      << "projection min_range=" << p.min_range << " max_range=" << p.max_range << " min_depth=" << p.min_depth << "\n"
      << "max_frames " << o.max_frames << " role "
      << (role == BagRole::kValidation ? "validation" : role == BagRole::kTraining ? "training" : "self-supervised training")
      << "\n";
  return key.str();
}

BagSamples loadBagSamples(const std::vector<std::string>& bags, const TrainConfig& config, BagRole role,
                          std::ostream& out, const std::function<bool()>& stop_requested) {
  BagSamples result;
  addBagSamples(result, bags, config, role, out, stop_requested);
  return result;
}

void addBagSamples(BagSamples& result, const std::vector<std::string>& bags, const TrainConfig& config, BagRole role,
                   std::ostream& out, const std::function<bool()>& stop_requested) {
  const rosio::BagFrameReader reader(readerOptions(config, role));
  const ProjectionOptions projection = projectionOptions(config);
  const bool need_gt = role == BagRole::kTraining && config.supervised();
  std::vector<std::pair<std::string, std::size_t>> listed;  // this call's bags, for the description
  for (const std::string& bag : bags) {
    if (!fs::is_regular_file(bag)) throw std::runtime_error("bag " + bag + " does not exist");
    // A bag read in another role (without its ground truth) keeps its own cache: both stay valid.
    const std::string file = config.cacheFolder() + "/" + (role == BagRole::kSelfSupervisedTraining ? "self_" : "") +
                             data::cacheFileName(bag);
    std::size_t frames = 0, skipped = 0;
    const auto t0 = std::chrono::steady_clock::now();
    bool rebuilt = false;
    const auto producer = [&](const data::SampleCache::Sink& sink) {
      out << "decoding " << bag << " into " << file << " ..." << std::endl;
      reader.read(bag, [&](const StereoLidarFrame& frame, const StereoLidarRig& rig) {
        if (stop_requested()) throw std::runtime_error("interrupted while decoding " + bag);
        ++frames;
        if (need_gt && frame.depth_gt.empty()) {
          ++skipped;
          return;
        }
        sink(data::makeTrainingSample(frame, rig, projection));
      });
      if (frames == skipped)
        throw std::runtime_error("bag " + bag + ": none of its " + std::to_string(frames) +
                                 " frames has a ground truth on " + config.gt_topic + " (supervised training)");
    };
    data::SampleCache cache = data::SampleCache::openOrBuild(file, bagCacheKey(bag, config, role), producer, &rebuilt);
    if (rebuilt) {
      out << "  " << cache.size() << " samples in "
          << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
      if (skipped) out << " (" << skipped << " frames without ground truth skipped)";
      out << "\n";
    } else {
      out << "using the cache of " << bag << " (" << cache.size() << " samples)\n";
    }
    listed.emplace_back(fs::path(bag).filename().string() + (role == BagRole::kSelfSupervisedTraining ? " self-supervised" : ""),
                        cache.size());
    result.samples.add(std::move(cache));
  }
  const std::string described = describeBags(listed);
  result.description += (result.description.empty() || described.empty() ? "" : ", ") + described;
}

std::string describeBags(const std::vector<std::pair<std::string, std::size_t>>& bags) {
  struct Entry {
    std::string name;
    std::size_t frames, times;
  };
  std::vector<Entry> entries;
  for (const auto& [name, frames] : bags) {
    auto it = std::find_if(entries.begin(), entries.end(), [&](const Entry& e) { return e.name == name && e.frames == frames; });
    if (it == entries.end()) entries.push_back({name, frames, 1});
    else ++it->times;
  }
  std::string s;
  for (const Entry& e : entries)
    s += (s.empty() ? "" : ", ") + e.name + " (" + std::to_string(e.frames) + (e.frames == 1 ? " frame" : " frames") +
         (e.times > 1 ? ", x" + std::to_string(e.times) : "") + ")";
  return s;
}

}  // namespace listereo::train
