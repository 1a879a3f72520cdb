#pragma once
/// @file Checkpoint files: weights (and BatchNorm statistics), optional optimizer state, the
/// ModelConfig the network was built from, and metadata. One torch::serialize archive per file,
/// serialised in memory and then written atomically (checked writes, fsync, rename), so a crash or
/// a full disk never leaves a half-written checkpoint. A digest covers every tensor (the optimizer
/// state included) and the metadata; a file that does not match it is refused. Before LibTorch
/// reads a file, every entry is checked to be one this package writes, with no code in it
/// (archive_code_check.h): loading a model file never runs code from it. The digest detects
/// corruption, not tampering: it is not a signature.

#include <cstdint>
#include <stdexcept>
#include <string>

#include <torch/torch.h>

#include "listereo/net/listereo_net.h"
#include "listereo/net/model_config.h"

namespace listereo::net {

/// Why a checkpoint could not be used; what() names the file and the problem.
struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Where a checkpoint came from.
struct CheckpointMetadata {
  std::string data;      ///< what it was trained on (data set, sequences, sample count)
  int64_t steps = 0;     ///< optimizer steps taken
  int64_t epoch = 0;     ///< epochs completed
  std::string date;      ///< ISO 8601 UTC; saveCheckpoint fills it in when empty
  std::string revision;  ///< source revision of the code that trained it (e.g. git describe)
};

/// What a checkpoint holds besides the tensors.
struct CheckpointInfo {
  ModelConfig config;
  CheckpointMetadata metadata;
  bool has_optimizer = false;  ///< optimizer state was saved (training checkpoints)
};

/// Writes `model` (and `optimizer`, when given) with its config and `metadata` to `path`.
/// @throws CheckpointError when the file cannot be written (disk full, file-size limit, no
///         permission): the temporary is removed and the old file, if any, stays intact
void saveCheckpoint(const std::string& path, LiStereoNet& model, const CheckpointMetadata& metadata,
                    const torch::optim::Optimizer* optimizer = nullptr);

/// A weights-only model file: config, weights, BatchNorm statistics and `metadata`, no optimizer
/// state (what ships and what listereo_adapt writes; about a third of a training checkpoint with
/// Adam's two moments). The same format, atomic write and digest as saveCheckpoint: the Engine,
/// listereo_eval and init_weights read it as they read a checkpoint; it cannot be resumed from.
/// @throws CheckpointError as saveCheckpoint
void saveWeights(const std::string& path, LiStereoNet& model, const CheckpointMetadata& metadata);

/// Config and metadata only (the weights are read but not kept).
/// @throws CheckpointError for a missing, truncated, corrupt or foreign file
CheckpointInfo readCheckpointInfo(const std::string& path);

/// Builds the network the checkpoint describes and loads its weights (on the CPU).
/// @param info out (optional): the checkpoint's config and metadata
/// @throws CheckpointError as readCheckpointInfo, or when the weights do not fit the stored config
LiStereoNet loadModel(const std::string& path, CheckpointInfo* info = nullptr);

/// Loads weights (and optimizer state, when `optimizer` is given) into an existing network.
/// @throws CheckpointError as loadModel, when the checkpoint's config differs from model's
///         (the message lists the differing fields), or when optimizer state is asked for but absent
///         or does not match its digest
CheckpointInfo loadCheckpoint(const std::string& path, LiStereoNet& model, torch::optim::Optimizer* optimizer = nullptr);

}  // namespace listereo::net
