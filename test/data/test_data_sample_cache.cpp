#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "listereo/data/sample_cache.h"
#include "listereo/data/sample_set.h"
#include "listereo/data/scan_rings.h"

using namespace listereo;
using namespace listereo::data;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("listereo_cache_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TrainingSample randomSample(int seed, bool with_gt, int rows = 24, int cols = 40) {
  cv::RNG rng(seed);
  TrainingSample s;
  s.stamp_ns = 1000 + seed;
  s.camera.fx = s.camera.fy = 300 + seed;
  s.camera.cx = cols / 2.0 + seed;
  s.camera.cy = rows / 2.0;
  s.camera.baseline = 0.54;
  s.camera.doffs = 0.25 * seed;
  s.camera.size = {cols, rows};
  s.left.create(rows, cols, CV_8UC3);
  s.right.create(rows, cols, CV_8UC3);
  rng.fill(s.left, cv::RNG::UNIFORM, 0, 256);
  rng.fill(s.right, cv::RNG::UNIFORM, 0, 256);
  s.sparse = cv::Mat::zeros(rows, cols, CV_32FC1);
  for (int k = 0; k < 40; ++k) s.sparse.at<float>(rng.uniform(0, rows), rng.uniform(0, cols)) = rng.uniform(1.f, 80.f);
  if (with_gt) {
    s.gt.create(rows, cols, CV_32FC1);  // dense: stored dense
    rng.fill(s.gt, cv::RNG::UNIFORM, 1.f, 80.f);
  }
  if (seed % 2) {  // rings where the sparse map has returns (samples from a scan), none for the others
    s.rings = cv::Mat(rows, cols, CV_16UC1, cv::Scalar(kNoRing));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (s.sparse.at<float>(r, c) > 0) s.rings.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>((r + 60 * c) % 64);
  }
  return s;
}

void expectSame(const TrainingSample& a, const TrainingSample& b) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.camera.fx, b.camera.fx);
  EXPECT_EQ(a.camera.fy, b.camera.fy);
  EXPECT_EQ(a.camera.cx, b.camera.cx);
  EXPECT_EQ(a.camera.cy, b.camera.cy);
  EXPECT_EQ(a.camera.baseline, b.camera.baseline);
  EXPECT_EQ(a.camera.doffs, b.camera.doffs);
  EXPECT_EQ(b.camera.size, b.left.size());
  EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.right, b.right, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a.sparse, b.sparse, cv::NORM_INF), 0);
  ASSERT_EQ(a.hasGroundTruth(), b.hasGroundTruth());
  if (a.hasGroundTruth()) EXPECT_EQ(cv::norm(a.gt, b.gt, cv::NORM_INF), 0);
  ASSERT_EQ(a.rings.empty(), b.rings.empty());
  if (!a.rings.empty()) {
    EXPECT_EQ(b.rings.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(a.rings, b.rings, cv::NORM_INF), 0);
  }
}

SampleCache::Producer producerOf(const std::vector<TrainingSample>& samples, int* calls) {
  return [&samples, calls](const SampleCache::Sink& sink) {
    ++*calls;
    for (const auto& s : samples) sink(s);
  };
}

}  // namespace

TEST(SampleCache, RoundTripIsExact) {
  TempDir dir;
  std::vector<TrainingSample> samples{randomSample(1, true), randomSample(2, false), randomSample(3, true)};
  samples[1].left = samples[1].left(cv::Rect(0, 0, 40, 24)).clone();
  int calls = 0;
  bool rebuilt = false;
  const std::string file = (dir.path / "a.samples").string();
  const SampleCache cache = SampleCache::openOrBuild(file, "key-1", producerOf(samples, &calls), &rebuilt);
  EXPECT_TRUE(rebuilt);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(cache.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) expectSame(cache.read(i), samples[i]);
  EXPECT_THROW(cache.read(3), std::out_of_range);
  EXPECT_FALSE(fs::exists(file + ".tmp." + std::to_string(::getpid())));
  // A view (crop of a larger image) is stored by rows, not as its parent's memory.
  TrainingSample big = randomSample(4, true, 50, 90);
  const cv::Rect window(5, 7, 40, 24);
  TrainingSample view = big;
  view.left = big.left(window);
  view.right = big.right(window);
  view.sparse = big.sparse(window);
  view.gt = big.gt(window);
  view.camera.size = window.size();
  std::vector<TrainingSample> views{view};
  const SampleCache vc = SampleCache::openOrBuild((dir.path / "v.samples").string(), "k", producerOf(views, &calls));
  expectSame(vc.read(0), views[0]);
}

TEST(SampleCache, SameKeyReusesADifferentKeyRebuilds) {
  TempDir dir;
  const std::string file = (dir.path / "a.samples").string();
  std::vector<TrainingSample> first{randomSample(1, false)}, second{randomSample(5, false), randomSample(6, false)};
  int calls = 0;
  bool rebuilt = true;
  SampleCache::openOrBuild(file, "bag=1 min_range=2.5", producerOf(first, &calls));
  const SampleCache again = SampleCache::openOrBuild(file, "bag=1 min_range=2.5", producerOf(second, &calls), &rebuilt);
  EXPECT_FALSE(rebuilt);
  EXPECT_EQ(calls, 1) << "a valid cache is not decoded again";
  EXPECT_EQ(again.size(), 1u);
  const SampleCache changed = SampleCache::openOrBuild(file, "bag=1 min_range=3", producerOf(second, &calls), &rebuilt);
  EXPECT_TRUE(rebuilt);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(changed.size(), 2u);
  expectSame(changed.read(1), second[1]);
  EXPECT_EQ(changed.key(), "bag=1 min_range=3");
}

TEST(SampleCache, TruncatedOrForeignFilesAreRebuiltAndNamedWhenOpened) {
  TempDir dir;
  const std::string file = (dir.path / "a.samples").string();
  std::vector<TrainingSample> samples{randomSample(1, true), randomSample(2, true)};
  int calls = 0;
  SampleCache::openOrBuild(file, "k", producerOf(samples, &calls));
  fs::resize_file(file, fs::file_size(file) - 100);
  try {
    SampleCache::open(file);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
  bool rebuilt = false;
  const SampleCache fixed = SampleCache::openOrBuild(file, "k", producerOf(samples, &calls), &rebuilt);
  EXPECT_TRUE(rebuilt);
  expectSame(fixed.read(1), samples[1]);
  std::ofstream(file) << "not a cache at all, but long enough to have a header and a footer";
  EXPECT_THROW(SampleCache::open(file), std::runtime_error);
  EXPECT_THROW(SampleCache::open((dir.path / "missing.samples").string()), std::runtime_error);
}

TEST(SampleCache, AFailedBuildKeepsThePreviousCache) {
  TempDir dir;
  const std::string file = (dir.path / "a.samples").string();
  std::vector<TrainingSample> samples{randomSample(1, false)};
  int calls = 0;
  SampleCache::openOrBuild(file, "old", producerOf(samples, &calls));
  const auto failing = [&](const SampleCache::Sink& sink) {
    sink(randomSample(9, false));
    throw std::runtime_error("bag ended early");
  };
  EXPECT_THROW(SampleCache::openOrBuild(file, "new", failing), std::runtime_error);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator{}), 1) << "only a.samples is left";
  const SampleCache old = SampleCache::open(file);
  EXPECT_EQ(old.key(), "old");
  expectSame(old.read(0), samples[0]);
  // Mixed sizes inside one sample are refused before anything is written.
  TrainingSample bad = randomSample(3, false);
  bad.right = cv::Mat(10, 10, CV_8UC3);
  std::vector<TrainingSample> bads{bad};
  EXPECT_THROW(SampleCache::openOrBuild(file, "bad", producerOf(bads, &calls)), std::invalid_argument);
  EXPECT_EQ(SampleCache::open(file).key(), "old");
}

TEST(SampleCache, FileIdentityChangesWithTheFile) {
  TempDir dir;
  const std::string bag = (dir.path / "drive.bag").string();
  std::ofstream(bag) << "12345";
  const std::string a = fileIdentity(bag);
  EXPECT_NE(a.find("size=5"), std::string::npos) << a;
  EXPECT_NE(a.find(fs::canonical(bag).string()), std::string::npos) << a;
  EXPECT_EQ(fileIdentity(bag), a);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::ofstream(bag) << "54321";  // same size, new mtime
  EXPECT_NE(fileIdentity(bag), a);
  EXPECT_THROW(fileIdentity((dir.path / "nope.bag").string()), std::runtime_error);
  EXPECT_EQ(cacheFileName(bag), cacheFileName((dir.path / "." / "drive.bag").string()));
  EXPECT_EQ(cacheFileName(bag).rfind("drive-", 0), 0u) << cacheFileName(bag);
  EXPECT_NE(cacheFileName(bag), cacheFileName((dir.path / "drive2.bag").string()));
}

TEST(SampleSet, IndexesAcrossSources) {
  TempDir dir;
  std::vector<TrainingSample> a{randomSample(1, false), randomSample(2, false)}, b{randomSample(3, true)};
  int calls = 0;
  SampleSet set;
  set.add(SampleCache::openOrBuild((dir.path / "a.samples").string(), "a", producerOf(a, &calls)));
  set.add(SampleCache::openOrBuild((dir.path / "b.samples").string(), "b", producerOf(b, &calls)));
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(set.sources(), 2u);
  expectSame(set.read(1), a[1]);
  expectSame(set.read(2), b[0]);
  EXPECT_THROW(set.read(3), std::out_of_range);
}
