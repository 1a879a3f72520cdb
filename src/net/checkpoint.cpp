#include "listereo/net/checkpoint.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <system_error>
#include <unistd.h>

namespace listereo::net {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "listereo-checkpoint";
constexpr int64_t kFormatVersion = 1;

std::string isoDateUtc() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// First line of a c10::Error: the rest is a C++ stack trace.
std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

// 64-bit FNV-1a over the names and bytes of all parameters and buffers, in registration order:
// torch's archive does not check every byte it reads, so a flipped bit would load silently.
uint64_t contentDigest(const torch::nn::Module& model) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const unsigned char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  auto add = [&](const std::string& name, const torch::Tensor& t) {
    mix(reinterpret_cast<const unsigned char*>(name.data()), name.size());
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    mix(static_cast<const unsigned char*>(c.data_ptr()), c.numel() * c.element_size());
  };
  for (const auto& p : model.named_parameters()) add(p.key(), p.value());
  for (const auto& b : model.named_buffers()) add(b.key(), b.value());
  return h;
}

struct OpenedArchive {
  torch::serialize::InputArchive archive;
  CheckpointInfo info;
  uint64_t digest = 0;
};

std::string readString(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isString())
    throw CheckpointError("checkpoint " + path + ": entry '" + key + "' is missing or not text");
  return v.toStringRef();
}

int64_t readInt(torch::serialize::InputArchive& a, const std::string& key, const std::string& path) {
  c10::IValue v;
  if (!a.try_read(key, v) || !v.isInt())
    throw CheckpointError("checkpoint " + path + ": entry '" + key + "' is missing or not an integer");
  return v.toInt();
}

// Tensors are mapped onto `device` (that of the network they will be loaded into).
void openArchive(const std::string& path, OpenedArchive& out, const torch::Device& device) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw CheckpointError("checkpoint " + path + " does not exist");
  if (!fs::is_regular_file(path, ec)) throw CheckpointError("checkpoint " + path + " is not a regular file");
  try {
    out.archive.load_from(path, device);
  } catch (const c10::Error& e) {
    throw CheckpointError("checkpoint " + path + " is truncated or corrupt (cannot read the archive: " +
                          firstLine(e.what()) + ")");
  }
  c10::IValue format;
  if (!out.archive.try_read("format", format) || !format.isString() || format.toStringRef() != kFormat)
    throw CheckpointError("checkpoint " + path + " is not a listereo checkpoint (no '" + kFormat + "' format entry)");
  const int64_t version = readInt(out.archive, "format_version", path);
  if (version != kFormatVersion)
    throw CheckpointError("checkpoint " + path + " has format version " + std::to_string(version) +
                          "; this build reads version " + std::to_string(kFormatVersion));
  try {
    out.info.config = ModelConfig::fromYaml(readString(out.archive, "config", path), "checkpoint " + path + " config");
  } catch (const std::invalid_argument& e) {
    throw CheckpointError(e.what());
  }
  CheckpointMetadata& m = out.info.metadata;
  m.data = readString(out.archive, "meta_data", path);
  m.steps = readInt(out.archive, "meta_steps", path);
  m.epoch = readInt(out.archive, "meta_epoch", path);
  m.date = readString(out.archive, "meta_date", path);
  m.revision = readString(out.archive, "meta_revision", path);
  out.info.has_optimizer = readInt(out.archive, "has_optimizer", path) != 0;
  out.digest = static_cast<uint64_t>(readInt(out.archive, "content_digest", path));
}

void loadWeights(OpenedArchive& opened, LiStereoNet& model, const std::string& path) {
  torch::serialize::InputArchive weights;
  try {
    opened.archive.read("model", weights);
    torch::NoGradGuard no_grad;
    model->load(weights);
  } catch (const c10::Error& e) {
    throw CheckpointError("checkpoint " + path + ": the weights do not fit its model config (" + firstLine(e.what()) +
                          ")");
  }
  if (contentDigest(*model) != opened.digest)
    throw CheckpointError("checkpoint " + path + " is corrupt: its weights do not match their stored digest");
}

}  // namespace

void saveCheckpoint(const std::string& path, LiStereoNet& model, const CheckpointMetadata& metadata,
                    const torch::optim::Optimizer* optimizer) {
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string(kFormat)));
  archive.write("format_version", c10::IValue(kFormatVersion));
  archive.write("config", c10::IValue(model->config().toYaml()));
  archive.write("meta_data", c10::IValue(metadata.data));
  archive.write("meta_steps", c10::IValue(metadata.steps));
  archive.write("meta_epoch", c10::IValue(metadata.epoch));
  archive.write("meta_date", c10::IValue(metadata.date.empty() ? isoDateUtc() : metadata.date));
  archive.write("meta_revision", c10::IValue(metadata.revision));
  archive.write("has_optimizer", c10::IValue(static_cast<int64_t>(optimizer != nullptr)));
  archive.write("content_digest", c10::IValue(static_cast<int64_t>(contentDigest(*model))));
  torch::serialize::OutputArchive weights;
  model->save(weights);
  archive.write("model", weights);
  if (optimizer) {
    torch::serialize::OutputArchive state;
    optimizer->save(state);
    archive.write("optimizer", state);
  }
  // Same folder as the target, so the rename is atomic on POSIX file systems.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  try {
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw CheckpointError("cannot write checkpoint " + path + ": " + firstLine(e.what()));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw CheckpointError("cannot move " + tmp + " to " + path + ": " + ec.message());
  }
}

CheckpointInfo readCheckpointInfo(const std::string& path) {
  OpenedArchive opened;
  openArchive(path, opened, torch::kCPU);
  return opened.info;
}

LiStereoNet loadModel(const std::string& path, CheckpointInfo* info) {
  OpenedArchive opened;
  openArchive(path, opened, torch::kCPU);
  LiStereoNet model(opened.info.config);
  loadWeights(opened, model, path);
  if (info) *info = opened.info;
  return model;
}

CheckpointInfo loadCheckpoint(const std::string& path, LiStereoNet& model, torch::optim::Optimizer* optimizer) {
  const torch::Device device = model->parameters().empty() ? torch::kCPU : model->parameters().front().device();
  OpenedArchive opened;
  openArchive(path, opened, device);
  const std::string diff = model->config().differences(opened.info.config);
  if (!diff.empty())
    throw CheckpointError("checkpoint " + path + " was saved for another model configuration (this model vs file: " +
                          diff + ")");
  if (optimizer && !opened.info.has_optimizer)
    throw CheckpointError("checkpoint " + path + " holds no optimizer state (saved for inference)");
  loadWeights(opened, model, path);
  if (optimizer) {
    torch::serialize::InputArchive state;
    try {
      opened.archive.read("optimizer", state);
      optimizer->load(state);
    } catch (const c10::Error& e) {
      throw CheckpointError("checkpoint " + path + ": its optimizer state does not fit this optimizer (" +
                            firstLine(e.what()) + ")");
    }
  }
  return opened.info;
}

}  // namespace listereo::net
