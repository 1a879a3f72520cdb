#include "listereo/train/real_pair_samples.h"

#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "listereo/data/sample_cache.h"
#include "listereo/data/stereo_pair_folder.h"

namespace listereo::train {
namespace {

namespace fs = std::filesystem;

// Bump when the way a pair becomes a sample changes: old caches are then rebuilt.
constexpr const char* kPairFormat = "listereo-real-pairs 1";

bool checkedPair(std::size_t i, std::size_t n) { return i == 0 || i == n / 2 || i + 1 == n; }

std::string describe(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

std::string realPairCacheKey(const data::StereoPairFolder& folder, const cv::Size& crop) {
  // The crop is in the key because the pairs are checked against it as they are decoded.
  std::string key = std::string(kPairFormat) + "\ncalibration " + data::fileIdentity(folder.calibration_file) +
                    "\nchecked against the crop " + describe(crop) + "\n";
  for (const auto& p : folder.pairs) key += data::fileIdentity(p.left) + "\n" + data::fileIdentity(p.right) + "\n";
  return key;
}

RealPairSamples loadRealPairSamples(const TrainConfig& config, std::ostream& out,
                                    const std::function<bool()>& stop_requested) {
  RealPairSamples result;
  const cv::Size crop(config.crop_width, config.crop_height);
  for (const std::string& entry : config.real_pairs) {
    const data::StereoPairFolder folder = data::openStereoPairFolder(entry);
    const std::string file = config.cacheFolder() + "/pairs_" + data::cacheFileName(entry);
    const auto producer = [&](const data::SampleCache::Sink& sink) {
      out << "decoding the stereo pairs of " << entry << " into " << file << " ..." << std::endl;
      for (std::size_t i = 0; i < folder.pairs.size(); ++i) {
        if (stop_requested()) throw std::runtime_error("interrupted while decoding " + entry);
        data::TrainingSample s = data::readStereoPair(folder, i, checkedPair(i, folder.pairs.size()));
        // A crop larger than the pair would fail mid-training: say it now, with the file.
        if (crop.width > 0 && (s.size().width < crop.width || s.size().height < crop.height))
          throw std::invalid_argument("stereo pair " + folder.pairs[i].left + " is " + describe(s.size()) +
                                      ", smaller than the training crop " + describe(crop) +
                                      " (crop_width, crop_height)");
        sink(s);
      }
    };
    data::SampleCache cache = data::SampleCache::openOrBuild(file, realPairCacheKey(folder, crop), producer);
    out << "real stereo pairs " << entry << ": " << cache.size() << (cache.size() == 1 ? " pair" : " pairs")
        << " (f*B " << cache.read(0).focalBaseline() << " px*m), photometric and smoothness only\n";
    const std::string name = fs::path(entry).filename().string() + " (" + std::to_string(cache.size()) +
                             (cache.size() == 1 ? " pair)" : " pairs)");
    result.description += (result.description.empty() ? "real pairs: " : ", ") + name;
    result.samples.add(std::move(cache));
  }
  return result;
}

}  // namespace listereo::train
