// Real stereo pairs without LiDAR (data/stereo_pair_folder.h, data/row_alignment.h) and the batches
// that mix them into the streets (data/mixed_epoch_order.h), on pairs the test generates.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include <opencv2/imgproc.hpp>

#include "common/error_of.h"
#include "common/stereo_pair_files.h"
#include "common/test_util.h"
#include "listereo/data/epoch_order.h"
#include "listereo/data/mixed_epoch_order.h"
#include "listereo/data/row_alignment.h"
#include "listereo/data/stereo_pair_folder.h"

using namespace listereo;
using namespace listereo::data;
using listereo::test::errorOf;
namespace fs = std::filesystem;

TEST(StereoPairFolder, SubfolderLayoutLoadsWithFocalBaselineSizeAndNoLidar) {
  test::TempDir dir;
  test::writePairFolder(dir / "rec", 3);
  const StereoPairFolder folder = openStereoPairFolder(dir / "rec");
  ASSERT_EQ(folder.pairs.size(), 3u);
  EXPECT_EQ(fs::path(folder.pairs[1].left).filename(), "pair_1.png");
  EXPECT_EQ(fs::path(folder.pairs[1].right).parent_path().filename(), "right");
  for (std::size_t i = 0; i < 3; ++i) {
    const TrainingSample s = readStereoPair(folder, i, /*check_rows=*/true);
    EXPECT_DOUBLE_EQ(s.focalBaseline(), test::kPairFocalBaseline);
    EXPECT_EQ(s.size(), cv::Size(288, 72));
    EXPECT_EQ(s.left.type(), CV_8UC3);
    EXPECT_DOUBLE_EQ(s.camera.cx, 144);  // the image centre when cx is not given
    ASSERT_EQ(s.sparse.type(), CV_32FC1);
    EXPECT_EQ(cv::countNonZero(s.sparse), 0);  // no return: the network input of a frame without LiDAR
    EXPECT_FALSE(s.hasGroundTruth());
    EXPECT_TRUE(s.rings.empty() && s.sparse_target.empty());
  }
}

TEST(StereoPairFolder, SuffixLayoutAndACalibrationOutsideTheReadOnlyFolder) {
  test::TempDir dir;
  fs::create_directories(dir / "karlsruhe");
  for (int k = 1; k <= 2; ++k) {
    auto [left, right] = test::planePair(k, 10);
    cv::Mat grey_left, grey_right;  // greyscale .pgm, as the Karlsruhe pairs
    cv::cvtColor(left, grey_left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right, grey_right, cv::COLOR_BGR2GRAY);
    util::writeImageFile(dir / ("karlsruhe/urban" + std::to_string(k) + "_left.pgm"), grey_left);
    util::writeImageFile(dir / ("karlsruhe/urban" + std::to_string(k) + "_right.pgm"), grey_right);
  }
  util::writeFileAtomically(dir / "karlsruhe.yaml", "fx: 640\nbaseline: 0.57\ncx: 100\ncy: 30\nrectified: true\npairs: karlsruhe\n");
  const StereoPairFolder folder = openStereoPairFolder(dir / "karlsruhe.yaml");
  ASSERT_EQ(folder.pairs.size(), 2u);
  EXPECT_EQ(fs::path(folder.pairs[0].left).filename(), "urban1_left.pgm");
  EXPECT_EQ(fs::path(folder.pairs[0].right).filename(), "urban1_right.pgm");
  const TrainingSample s = readStereoPair(folder, 1, true);
  EXPECT_NEAR(s.focalBaseline(), 640 * 0.57, 1e-9);
  EXPECT_EQ(s.left.type(), CV_8UC3);  // grey read as BGR
  EXPECT_DOUBLE_EQ(s.camera.cx, 100);
  EXPECT_DOUBLE_EQ(s.camera.cy, 30);

  // One pair named left.png + right.png (the KITTI pair's layout).
  fs::create_directories(dir / "one");
  const auto [l, r] = test::planePair(5, 12);
  util::writeImageFile(dir / "one/left.png", l);
  util::writeImageFile(dir / "one/right.png", r);
  util::writeFileAtomically(dir / "one/stereo_pairs.yaml", test::kPairCalibration);
  EXPECT_EQ(openStereoPairFolder(dir / "one").pairs.size(), 1u);

  // A KITTI raw drive's layout, named by the YAML.
  fs::create_directories(dir / "drive/image_02/data");
  fs::create_directories(dir / "drive/image_03/data");
  util::writeImageFile(dir / "drive/image_02/data/0000000000.png", l);
  util::writeImageFile(dir / "drive/image_03/data/0000000000.png", r);
  util::writeFileAtomically(dir / "drive.yaml", test::kPairCalibration + "pairs: drive\nleft_folder: image_02/data\n"
                                          "right_folder: image_03/data\n");
  const StereoPairFolder drive = openStereoPairFolder(dir / "drive.yaml");
  ASSERT_EQ(drive.pairs.size(), 1u);
  EXPECT_EQ(drive.pairs[0].right, dir / "drive/image_03/data/0000000000.png");
}

TEST(StereoPairFolder, BadInputIsRefusedNamingTheFile) {
  test::TempDir dir;
  test::writePairFolder(dir / "rec", 2);

  fs::remove(dir / "rec/right/pair_1.png");
  std::string e = errorOf([&] { openStereoPairFolder(dir / "rec"); });
  EXPECT_NE(e.find("right/pair_1.png is missing"), std::string::npos) << e;

  test::writePairFolder(dir / "sizes", 1);
  util::writeImageFile(dir / "sizes/right/pair_0.png", cv::Mat(70, 288, CV_8UC3, cv::Scalar(9, 9, 9)));
  e = errorOf([&] { readStereoPair(openStereoPairFolder(dir / "sizes"), 0, false); });
  EXPECT_NE(e.find("differ in size (288x72 and 288x70)"), std::string::npos) << e;
  EXPECT_NE(e.find("sizes/left/pair_0.png"), std::string::npos) << e;

  test::writePairFolder(dir / "nocal", 1);
  fs::remove(dir / "nocal/stereo_pairs.yaml");
  e = errorOf([&] { openStereoPairFolder(dir / "nocal"); });
  EXPECT_NE(e.find("no calibration"), std::string::npos) << e;
  EXPECT_NE(e.find("nocal/stereo_pairs.yaml"), std::string::npos) << e;

  for (const std::string& bad : {"fx: 200\nrectified: true\n", "fx: 200\nbaseline: 0.5\n",
                                 "fx: 200\nbaseline: 0.5\nrectified: false\n", "fx: 200\nbaseline: 0.5\nrectified: true\nf: 3\n",
                                 "fx: 200\nbaseline: -0.5\nrectified: true\n"}) {
    util::writeFileAtomically(dir / "nocal/stereo_pairs.yaml", bad);
    e = errorOf([&] { openStereoPairFolder(dir / "nocal"); });
    EXPECT_NE(e.find("nocal/stereo_pairs.yaml"), std::string::npos) << bad << " -> " << e;
  }
  EXPECT_NE(e.find("baseline [m] must be given and > 0"), std::string::npos) << e;

  e = errorOf([&] { openStereoPairFolder(dir / "nowhere"); });
  EXPECT_NE(e.find("nowhere do not exist"), std::string::npos) << e;
  fs::create_directories(dir / "empty");
  util::writeFileAtomically(dir / "empty/stereo_pairs.yaml", test::kPairCalibration);
  e = errorOf([&] { openStereoPairFolder(dir / "empty"); });
  EXPECT_NE(e.find("no pairs"), std::string::npos) << e;
}

TEST(StereoPairFolder, RowsThatDoNotAlignAreRefusedAsNotRectified) {
  const auto [left, right] = test::planePair(3, 10);
  const RowAlignment aligned = measureRowAlignment(left, right);
  EXPECT_GE(aligned.matches, 20u);
  EXPECT_EQ(aligned.vertical_offset, 0);
  const auto [l4, r4] = test::planePair(3, 10, {288, 72}, 4);
  const RowAlignment shifted = measureRowAlignment(l4, r4);
  EXPECT_GE(shifted.matches, 20u);
  EXPECT_EQ(shifted.vertical_offset, 4);

  test::TempDir dir;
  test::writePairFolder(dir / "raw", 1);
  util::writeImageFile(dir / "raw/left/pair_0.png", l4);
  util::writeImageFile(dir / "raw/right/pair_0.png", r4);
  const StereoPairFolder folder = openStereoPairFolder(dir / "raw");
  const std::string e = errorOf([&] { readStereoPair(folder, 0, true); });
  EXPECT_NE(e.find("is not rectified"), std::string::npos) << e;
  EXPECT_NE(e.find("raw/left/pair_0.png"), std::string::npos) << e;
  EXPECT_EQ(errorOf([&] { readStereoPair(folder, 0, false); }), "");  // the check is what refuses it
}

TEST(MixedEpochPlan, WithoutASecondarySourceItIsTheEpochPlan) {
  for (int rank : {0, 1}) {
    const EpochPlan plain(23, 4, rank, 2, 7, 3);
    const MixedEpochPlan mixed(23, 0, 0.0, 4, rank, 2, 7, 3);
    const MixedEpochPlan unused(23, 5, 0.0, 4, rank, 2, 7, 3);
    ASSERT_EQ(mixed.steps(), plain.steps());
    ASSERT_EQ(unused.steps(), plain.steps());
    for (std::size_t t = 0; t < plain.steps(); ++t) {
      std::vector<std::size_t> a, b;
      for (const MixedSlot& s : mixed.batch(t)) {
        a.push_back(s.index);
        EXPECT_FALSE(s.secondary);
      }
      for (const MixedSlot& s : unused.batch(t)) b.push_back(s.index);
      EXPECT_EQ(a, plain.batch(t));
      EXPECT_EQ(b, plain.batch(t));
    }
  }
  EXPECT_NE(errorOf([] { MixedEpochPlan(3, 0, 0.0, 4, 0, 1, 1, 0); }).find("fewer than batch 4"), std::string::npos);
}

TEST(MixedEpochPlan, TheShareIsWhatWasAskedOverManyBatchesAndDeterministic) {
  struct Case {
    double share;
    std::size_t batch;
  };
  for (const Case c : {Case{0.25, 4}, Case{0.25, 10}, Case{0.1, 4}, Case{0.5, 3}, Case{0.9, 2}}) {
    const MixedEpochPlan plan(5000, 3, c.share, c.batch, 0, 1, 11, 2);
    std::size_t secondary = 0, slots = 0;
    std::set<std::size_t> primary_seen, draws;
    for (std::size_t t = 0; t < plan.steps(); ++t) {
      const std::vector<MixedSlot> batch = plan.batch(t);
      ASSERT_EQ(batch.size(), c.batch);
      std::size_t here = 0;
      for (const MixedSlot& s : batch) {
        EXPECT_TRUE(draws.insert(s.draw).second) << "a draw seeds one slot only";
        if (s.secondary) {
          ++here;
          EXPECT_LT(s.index, 3u);
        } else {
          EXPECT_TRUE(primary_seen.insert(s.index).second) << "a street sample once per epoch";
        }
      }
      // Per batch within one slot of the share; over the run exact to one slot.
      EXPECT_LE(std::abs(static_cast<double>(here) - c.share * c.batch), 1.0);
      secondary += here;
      slots += c.batch;
    }
    ASSERT_GT(plan.steps(), 100u);
    EXPECT_LE(std::abs(static_cast<double>(secondary) - c.share * static_cast<double>(slots)), 1.0)
        << c.share << " x " << c.batch << ": " << secondary << " of " << slots;
    EXPECT_EQ(primary_seen.size(), slots - secondary);
    EXPECT_GT(primary_seen.size() + c.batch, 5000u) << "the epoch uses every street sample but part of a batch";
    // Deterministic: the same arguments give the same batches; another epoch another order.
    const MixedEpochPlan again(5000, 3, c.share, c.batch, 0, 1, 11, 2), next(5000, 3, c.share, c.batch, 0, 1, 11, 3);
    bool differs = false;
    for (std::size_t t = 0; t < 20; ++t) {
      const auto a = plan.batch(t), b = again.batch(t), n = next.batch(t);
      for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].index, b[k].index);
        EXPECT_EQ(a[k].secondary, b[k].secondary);
        differs = differs || a[k].index != n[k].index;
      }
    }
    EXPECT_TRUE(differs);
  }
  EXPECT_NE(errorOf([] { MixedEpochPlan(10, 2, 1.0, 4, 0, 1, 1, 0); }).find("[0, 1)"), std::string::npos);
  EXPECT_NE(errorOf([] { MixedEpochPlan(10, 0, 0.5, 4, 0, 1, 1, 0); }).find("no secondary samples"), std::string::npos);
}

TEST(MixedEpochPlan, EveryPairIsUsedAndRanksShareTheStream) {
  // 4 pairs, 2 ranks, share 0.5 of batch 2: each rank one pair per step, the two ranks different pairs.
  const MixedEpochPlan r0(400, 4, 0.5, 2, 0, 2, 5, 0), r1(400, 4, 0.5, 2, 1, 2, 5, 0);
  ASSERT_EQ(r0.steps(), r1.steps());
  std::vector<int> uses(4, 0);
  for (std::size_t t = 0; t < r0.steps(); ++t) {
    const MixedSlot a = r0.batch(t).back(), b = r1.batch(t).back();
    ASSERT_TRUE(a.secondary && b.secondary);
    ++uses[a.index];
    ++uses[b.index];
    EXPECT_NE(a.index, b.index) << "step " << t;  // positions 2t and 2t+1 of one permutation cycle
  }
  for (int u : uses) EXPECT_EQ(u, static_cast<int>(r0.steps()) / 2) << "each cycle is a permutation of the pairs";
}
