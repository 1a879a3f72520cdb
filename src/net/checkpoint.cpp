#include "listereo/net/checkpoint.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "listereo/net/archive_code_check.h"
#include "listereo/util/atomic_file.h"

namespace listereo::net {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "listereo-checkpoint";
// 1: digest over the weights only, optimizer state as a nested archive. 2: the optimizer state
// as the bytes of its own archive, a digest over every tensor and over the metadata resume uses.
constexpr int64_t kFormatVersion = 2;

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

// 64-bit FNV-1a: torch's archive does not check every byte it reads, so a flipped bit would load silently.
struct Digest {
  uint64_t h = 1469598103934665603ull;
  void mix(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  void add(const std::string& s) {
    const uint64_t n = s.size();
    mix(&n, sizeof n);  // the length first, so that "ab"+"c" and "a"+"bc" differ
    mix(s.data(), s.size());
  }
  void add(int64_t v) { mix(&v, sizeof v); }
  void add(const std::string& name, const torch::Tensor& t) {
    mix(name.data(), name.size());  // as format 1 did, so that its files keep their digest
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    mix(c.data_ptr(), c.numel() * c.element_size());
  }
};

// The names and bytes of all parameters and buffers, in registration order.
void addModel(Digest& d, const torch::nn::Module& model) {
  for (const auto& p : model.named_parameters()) d.add(p.key(), p.value());
  for (const auto& b : model.named_buffers()) d.add(b.key(), b.value());
}

// Format 1's digest: the weights only.
uint64_t weightsDigest(const torch::nn::Module& model) {
  Digest d;
  addModel(d, model);
  return d.h;
}

// Format 2's digest: the weights, the config and every metadata entry (resume reads its step count,
// epoch and training state from them).
uint64_t contentDigest(const torch::nn::Module& model, const std::string& config_yaml, const CheckpointMetadata& m,
                       bool has_optimizer) {
  Digest d;
  addModel(d, model);
  d.add(config_yaml);
  d.add(m.data);
  d.add(m.steps);
  d.add(m.epoch);
  d.add(m.date);
  d.add(m.revision);
  d.add(static_cast<int64_t>(has_optimizer));
  return d.h;
}

uint64_t bytesDigest(const void* data, std::size_t n) {
  Digest d;
  d.mix(data, n);
  return d.h;
}

// An archive as the bytes of its file, in memory: nothing reaches the disk until the whole
// checkpoint is serialised (LibTorch's file writer throws from a destructor on a full disk).
std::string serialise(torch::serialize::OutputArchive& archive) {
  std::string bytes;
  archive.save_to([&bytes](const void* data, std::size_t n) {
    bytes.append(static_cast<const char*>(data), n);
    return n;
  });
  return bytes;
}

struct OpenedArchive {
  torch::serialize::InputArchive archive;
  CheckpointInfo info;
  int64_t version = 0;
  std::string config_yaml;
  uint64_t digest = 0;
  uint64_t optimizer_digest = 0;  // format 2 with optimizer state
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

// The file's bytes, read once: the code check and the archive reader see the same bytes.
std::string readFileBytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw CheckpointError("checkpoint " + path + " does not exist");
  if (!fs::is_regular_file(path, ec)) throw CheckpointError("checkpoint " + path + " is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  constexpr std::uintmax_t kMaxBytes = std::uintmax_t{4} << 30;  // the paper's network with Adam is 250 MB
  if (ec || size > kMaxBytes)
    throw CheckpointError("checkpoint " + path + (ec ? " cannot be read: " + ec.message() : " is larger than 4 GiB"));
  std::ifstream in(path, std::ios::binary);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(bytes.size())))
    throw CheckpointError("checkpoint " + path + " cannot be read");
  return bytes;
}

// Refuses an archive that holds code before LibTorch reads it (archive_code_check.h).
void requireNoCode(const void* data, std::size_t size, const std::string& what) {
  if (const std::string problem = archiveCodeProblem(data, size, what); !problem.empty()) throw CheckpointError(problem);
}

// Tensors are mapped onto `device` (that of the network they will be loaded into).
void openArchive(const std::string& path, OpenedArchive& out, const torch::Device& device) {
  const std::string bytes = readFileBytes(path);
  requireNoCode(bytes.data(), bytes.size(), "checkpoint " + path);
  try {
    out.archive.load_from(bytes.data(), bytes.size(), device);
  } catch (const c10::Error& e) {
    throw CheckpointError("checkpoint " + path + " is truncated or corrupt (cannot read the archive: " +
                          firstLine(e.what()) + ")");
  }
  c10::IValue format;
  if (!out.archive.try_read("format", format) || !format.isString() || format.toStringRef() != kFormat)
    throw CheckpointError("checkpoint " + path + " is not a listereo checkpoint (no '" + kFormat + "' format entry)");
  const int64_t version = readInt(out.archive, "format_version", path);
  if (version < 1 || version > kFormatVersion)
    throw CheckpointError("checkpoint " + path + " has format version " + std::to_string(version) +
                          "; this build reads versions 1 to " + std::to_string(kFormatVersion));
  out.version = version;
  out.config_yaml = readString(out.archive, "config", path);
  try {
    out.info.config = ModelConfig::fromYaml(out.config_yaml, "checkpoint " + path + " config");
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
  if (version >= 2 && out.info.has_optimizer)
    out.optimizer_digest = static_cast<uint64_t>(readInt(out.archive, "optimizer_digest", path));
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
  const uint64_t digest = opened.version >= 2 ? contentDigest(*model, opened.config_yaml, opened.info.metadata,
                                                               opened.info.has_optimizer)
                                               : weightsDigest(*model);
  if (digest != opened.digest)
    throw CheckpointError("checkpoint " + path + " is corrupt: its weights" +
                          (opened.version >= 2 ? " or metadata" : "") + " do not match their stored digest");
}

// Checks the optimizer state against its digest before the optimizer sees it, then loads it.
void loadOptimizer(OpenedArchive& opened, torch::optim::Optimizer& optimizer, const std::string& path) {
  torch::serialize::InputArchive state;
  if (opened.version >= 2) {
    torch::Tensor bytes;
    if (!opened.archive.try_read("optimizer_state", bytes) || bytes.scalar_type() != torch::kUInt8)
      throw CheckpointError("checkpoint " + path + ": entry 'optimizer_state' is missing or not bytes");
    bytes = bytes.to(torch::kCPU).contiguous();
    const auto* data = static_cast<const char*>(bytes.data_ptr());
    if (bytesDigest(data, static_cast<std::size_t>(bytes.numel())) != opened.optimizer_digest)
      throw CheckpointError("checkpoint " + path + " is corrupt: its optimizer state does not match its stored "
                            "digest; resuming from it would not continue the same run (start from its weights with "
                            "init_weights instead)");
    requireNoCode(data, static_cast<std::size_t>(bytes.numel()), "checkpoint " + path + ": its optimizer state");
    try {
      state.load_from(data, static_cast<std::size_t>(bytes.numel()));
    } catch (const c10::Error& e) {
      throw CheckpointError("checkpoint " + path + ": its optimizer state cannot be read (" + firstLine(e.what()) + ")");
    }
  } else {
    try {
      opened.archive.read("optimizer", state);
    } catch (const c10::Error& e) {
      throw CheckpointError("checkpoint " + path + ": its optimizer state cannot be read (" + firstLine(e.what()) + ")");
    }
  }
  try {
    optimizer.load(state);
  } catch (const c10::Error& e) {
    throw CheckpointError("checkpoint " + path + ": its optimizer state does not fit this optimizer (" +
                          firstLine(e.what()) + ")");
  }
}

}  // namespace

void saveCheckpoint(const std::string& path, LiStereoNet& model, const CheckpointMetadata& metadata,
                    const torch::optim::Optimizer* optimizer) {
  CheckpointMetadata meta = metadata;
  if (meta.date.empty()) meta.date = isoDateUtc();
  const std::string config_yaml = model->config().toYaml();
  std::string bytes;
  try {
    torch::serialize::OutputArchive archive;
    archive.write("format", c10::IValue(std::string(kFormat)));
    archive.write("format_version", c10::IValue(kFormatVersion));
    archive.write("config", c10::IValue(config_yaml));
    archive.write("meta_data", c10::IValue(meta.data));
    archive.write("meta_steps", c10::IValue(meta.steps));
    archive.write("meta_epoch", c10::IValue(meta.epoch));
    archive.write("meta_date", c10::IValue(meta.date));
    archive.write("meta_revision", c10::IValue(meta.revision));
    archive.write("has_optimizer", c10::IValue(static_cast<int64_t>(optimizer != nullptr)));
    archive.write("content_digest",
                  c10::IValue(static_cast<int64_t>(contentDigest(*model, config_yaml, meta, optimizer != nullptr))));
    torch::serialize::OutputArchive weights;
    model->save(weights);
    archive.write("model", weights);
    if (optimizer) {
      // Stored as the bytes of its own archive, so that one digest covers all of its tensors and options.
      torch::serialize::OutputArchive state;
      optimizer->save(state);
      std::string state_bytes = serialise(state);
      archive.write("optimizer_digest", c10::IValue(static_cast<int64_t>(bytesDigest(state_bytes.data(), state_bytes.size()))));
      archive.write("optimizer_state",
                    torch::from_blob(state_bytes.data(), {static_cast<int64_t>(state_bytes.size())}, torch::kUInt8).clone());
    }
    bytes = serialise(archive);
  } catch (const c10::Error& e) {
    throw CheckpointError("cannot write checkpoint " + path + ": serialising failed: " + firstLine(e.what()));
  }
  try {
    util::writeFileAtomically(path, bytes.data(), bytes.size());
  } catch (const util::FileWriteError& e) {
    throw CheckpointError(std::string("checkpoint not saved: ") + e.what());
  }
}

void saveWeights(const std::string& path, LiStereoNet& model, const CheckpointMetadata& metadata) {
  saveCheckpoint(path, model, metadata, nullptr);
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
  if (optimizer) loadOptimizer(opened, *optimizer, path);
  return opened.info;
}

}  // namespace listereo::net
