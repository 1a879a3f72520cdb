#pragma once
/// @file The decoded-sample cache: the samples of one source (a bag) in one binary file, so that
/// later epochs and later runs read raw pixels instead of decoding and synchronizing the bag
/// again. Each file records the key it was built for (the source's identity and every setting
/// that changes the samples); a different key, a truncated or foreign file means a rebuild.
///
/// Samples are read on demand with pread(), so a data set larger than memory works (the OS page
/// cache keeps the hot part), and one cache may be read from several threads.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "listereo/data/training_sample.h"

namespace listereo::data {

/// "path=<absolute path> size=<bytes> mtime_ns=<ns>": changes whenever the file is replaced or
/// rewritten. @throws std::runtime_error when the file does not exist.
std::string fileIdentity(const std::string& path);

/// A file name for the cache of `source_path`: its stem plus a hash of its absolute path
/// ("drive_0001-3fa2c1d0.samples"), stable across runs.
std::string cacheFileName(const std::string& source_path);

class SampleCache {
 public:
  using Sink = std::function<void(const TrainingSample&)>;
  /// Produces the samples of the source, calling the sink once per sample, in order.
  using Producer = std::function<void(const Sink& sink)>;

  /// Opens `file` when it is a complete cache built for `key`; otherwise runs `producer` into a
  /// new file (written as file + ".tmp.<pid>" through util/atomic_file.h, renamed when complete, so an
  /// interrupted build leaves the previous cache or nothing, and two processes building it do not
  /// collide). `rebuilt`, when given, says which happened.
  /// @throws whatever the producer throws (the partial file is removed), std::runtime_error on I/O errors.
  static SampleCache openOrBuild(const std::string& file, const std::string& key, const Producer& producer,
                                 bool* rebuilt = nullptr);

  /// Opens a complete cache file. @throws std::runtime_error naming the file when it is missing,
  ///         not a sample cache, of another format version, or truncated.
  static SampleCache open(const std::string& file);

  std::size_t size() const;
  /// Sample i as stored (new images, owned by the caller). @throws std::out_of_range, std::runtime_error.
  TrainingSample read(std::size_t i) const;
  const std::string& key() const;
  const std::string& path() const;

 private:
  struct File;
  explicit SampleCache(std::shared_ptr<const File> file);
  std::shared_ptr<const File> file_;
};

}  // namespace listereo::data
