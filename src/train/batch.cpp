#include "listereo/train/batch.h"

#include <stdexcept>
#include <string>

#include "listereo/data/augmentation.h"
#include "listereo/data/epoch_order.h"
#include "listereo/data/sampling.h"
#include "listereo/net/preprocessing.h"
#include "listereo/train/train_config.h"

namespace listereo::train {
namespace {

// Writes into `slot` (a [1, C, H, W] view of the batch tensor); preprocessing reuses a buffer of
// the right shape, and the copy below only runs if it ever allocates its own.
template <class Fill>
void fillSlot(torch::Tensor batch, std::int64_t b, Fill&& fill) {
  const torch::Tensor view = batch.narrow(0, b, 1);
  torch::Tensor slot = view;
  fill(slot);
  if (!slot.is_same(view)) view.copy_(slot);
}

// A CV_32FC1 image (possibly a crop view, rows apart by its step) into a [1, H, W] slot.
void copyDepth(const cv::Mat& depth, torch::Tensor slot) {
  slot.copy_(torch::from_blob(depth.data, {1, depth.rows, depth.cols},
                              {static_cast<std::int64_t>(depth.total()), static_cast<std::int64_t>(depth.step1()), 1},
                              torch::kFloat32));
}

}  // namespace

Batch Batch::to(const torch::Device& device) const {
  if (device.is_cpu()) return *this;
  return {left.to(device), right.to(device), sparse_inverted.to(device), depth_target.to(device),
          focal_baseline.to(device), no_surface.to(device)};
}

Batch makeBatch(const std::vector<data::TrainingSample>& samples, float d_max, Supervision supervision) {
  if (samples.empty()) throw std::invalid_argument("makeBatch: no samples");
  const cv::Size size = samples.front().size();
  const auto B = static_cast<std::int64_t>(samples.size());
  Batch batch;
  batch.left = torch::empty({B, 3, size.height, size.width});
  batch.right = torch::empty({B, 3, size.height, size.width});
  batch.sparse_inverted = torch::empty({B, 1, size.height, size.width});
  batch.depth_target = torch::empty({B, 1, size.height, size.width});
  batch.focal_baseline = torch::empty({B}, torch::kFloat64);
  auto fb = batch.focal_baseline.accessor<double, 1>();
  cv::Mat scratch;
  for (std::int64_t b = 0; b < B; ++b) {
    const data::TrainingSample& s = samples[static_cast<std::size_t>(b)];
    if (s.size() != size)
      throw std::invalid_argument("makeBatch: sample " + std::to_string(b) + " is " + std::to_string(s.size().width) +
                                  "x" + std::to_string(s.size().height) + ", the first is " +
                                  std::to_string(size.width) + "x" + std::to_string(size.height) +
                                  " (crop, or use images of one size)");
    if (supervision == Supervision::kGroundTruth && !s.hasGroundTruth())
      throw std::invalid_argument("makeBatch: supervised training, but the sample at stamp " +
                                  std::to_string(s.stamp_ns) + " has no ground truth");
    fillSlot(batch.left, b, [&](torch::Tensor& t) { net::imageToTensor(s.left, scratch, t); });
    fillSlot(batch.right, b, [&](torch::Tensor& t) { net::imageToTensor(s.right, scratch, t); });
    fillSlot(batch.sparse_inverted, b, [&](torch::Tensor& t) { net::sparseDepthToTensor(s.sparse, d_max, t); });
    const bool use_gt = supervision != Supervision::kSelf && s.hasGroundTruth();
    copyDepth(use_gt ? s.gt : s.sparse_target.empty() ? s.sparse : s.sparse_target, batch.depth_target[b]);
    fb[b] = s.focalBaseline();
  }
  // Returns between D_max and the projection's max_range (100 and 120 m by default) are not in the
  // input (sparseDepthToTensor drops them) and beyond the network's depth range: no target either.
  // +Inf in a ground truth is "no surface" (the depth_gt message's convention, TrainingSample::gt): a label, no target.
  batch.no_surface = torch::isinf(batch.depth_target).to(torch::kFloat32);
  batch.depth_target.masked_fill_(batch.depth_target > d_max, 0.f);
  batch.focal_baseline = batch.focal_baseline.to(torch::kFloat32);
  return batch;
}

Supervision supervisionOf(const TrainConfig& c) {
  return c.mixedSupervision() ? Supervision::kMixed : c.supervised() ? Supervision::kGroundTruth : Supervision::kSelf;
}

data::TrainingSample prepareSample(const data::TrainingSample& stored, const TrainConfig& config, int epoch,
                                   std::size_t index) {
  data::SamplingOptions sampling;
  sampling.crop = {config.crop_width, config.crop_height};
  sampling.los = config.los;
  sampling.target_full_scan = config.depth_target == "scan";
  sampling.held_out_fraction = config.held_out_fraction;
  sampling.held_out_seed = config.held_out_seed;
  const std::uint64_t seed = data::mixSeed(config.seed, epoch, index);
  return data::augmentSample(data::prepareTrainingInput(stored, sampling, seed), config.augmentation,
                             data::mixSeed(seed, 0xa06), sampling.target_full_scan);
}

}  // namespace listereo::train
