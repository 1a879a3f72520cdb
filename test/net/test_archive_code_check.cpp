// Model files that would run code when loaded are refused before LibTorch reads them.

#include <filesystem>
#include <fstream>
#include <sstream>

#include <caffe2/serialize/inline_container.h>
#include <gtest/gtest.h>

#include "listereo/net/archive_code_check.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/engine.h"
#include "net_test_utils.h"

using namespace listereo::net;
namespace fs = std::filesystem;

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `source` with `text` appended to its entry `record` (and `extra` records added): a payload as a
// colleague's or a downloaded model file could carry it.
void plant(const std::string& source, const std::string& target, const std::string& record, const std::string& text,
           const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  caffe2::serialize::PyTorchStreamReader reader(source);
  std::ofstream out(target, std::ios::binary);
  caffe2::serialize::PyTorchStreamWriter writer([&out](const void* data, std::size_t n) {
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
    return n;
  });
  for (const std::string& name : reader.getAllRecords()) {
    if (name == "version" || name == ".data/version") continue;  // the writer writes its own
    auto [data, n] = reader.getRecord(name);
    std::string bytes(static_cast<const char*>(data.get()), n);
    if (name == record) bytes += text;
    writer.writeRecord(name, bytes.data(), bytes.size());
  }
  for (const auto& [name, bytes] : extra) writer.writeRecord(name, bytes.data(), bytes.size());
  writer.writeEndOfFile();
}

// A __setstate__ that creates `marker` (torch.from_file with shared=True opens it O_CREAT; its result is
// used so that TorchScript does not drop the call): it runs when LibTorch unpickles the root module.
// LibTorch calls __setstate__ only beside a __getstate__ of the same type; Any takes the attribute dict.
std::string payload(const std::string& marker) {
  return "  def __getstate__(self) -> Any:\n"
         "    return 0\n"
         "  def __setstate__(self, state: Any) -> None:\n"
         "    self.format = str(torch.from_file(\"" + marker + "\", True, 4).size(0))\n"
         "    return None\n";
}

struct Files {
  Files() {
    dir = testing::TempDir() + "/listereo_archive_code_" + std::to_string(::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    clean = dir + "/clean.pt";
    torch::manual_seed(0);
    LiStereoNet net(test::tinyConfig());
    saveWeights(clean, net, {});
  }
  ~Files() { fs::remove_all(dir); }
  std::string dir, clean;
};

}  // namespace

TEST(ArchiveCodeCheck, APlantedSetstateIsRefusedWithoutRunning) {
  Files f;
  const std::string marker = f.dir + "/payload_ran";
  const std::string planted = f.dir + "/planted.pt";
  plant(f.clean, planted, "code/__torch__.py", payload(marker));

  std::string message;
  try {
    loadModel(planted);
  } catch (const CheckpointError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("holds code"), std::string::npos) << message;
  EXPECT_NE(message.find("def __getstate__"), std::string::npos) << message;
  EXPECT_THROW(readCheckpointInfo(planted), CheckpointError);
  EXPECT_THROW(Engine(planted, EngineOptions{}), CheckpointError);
  EXPECT_FALSE(fs::exists(marker)) << "the payload ran";

  // The payload is live: LibTorch's own reader runs it. So the refusal above is what kept it from running.
  torch::serialize::InputArchive raw;
  std::string raw_error;
  try {
    raw.load_from(planted);
  } catch (const c10::Error& e) {
    raw_error = e.what_without_backtrace();
  }
  EXPECT_TRUE(fs::exists(marker)) << "the test's payload did not run under LibTorch's reader: the test proves nothing ("
                                  << raw_error << ")";
}

TEST(ArchiveCodeCheck, TheFilesThisPackageWritesAreAccepted) {
  Files f;
  EXPECT_EQ(archiveCodeProblem(readAll(f.clean).data(), readAll(f.clean).size(), "clean"), "");
  const std::string shipped = std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt";
  const std::string bytes = readAll(shipped);
  EXPECT_EQ(archiveCodeProblem(bytes.data(), bytes.size(), shipped), "");
  // A training checkpoint: its optimizer state is an archive of its own, checked on resume.
  torch::manual_seed(0);
  LiStereoNet net(test::tinyConfig());
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  const std::string checkpoint = f.dir + "/checkpoint.pt";
  saveCheckpoint(checkpoint, net, {}, &adam);
  EXPECT_NO_THROW(loadCheckpoint(checkpoint, net, &adam));
}

TEST(ArchiveCodeCheck, EveryOtherKindOfEntryOrLineIsRefused) {
  Files f;
  const auto problemOf = [&](const std::string& record, const std::string& text,
                             const std::vector<std::pair<std::string, std::string>>& extra = {}) {
    const std::string planted = f.dir + "/x.pt";
    plant(f.clean, planted, record, text, extra);
    const std::string bytes = readAll(planted);
    return archiveCodeProblem(bytes.data(), bytes.size(), "x.pt");
  };
  EXPECT_NE(problemOf("code/__torch__.py", "  x = torch.ops.aten.from_file(\"/tmp/a\", True, 4)\n").find("holds code"),
            std::string::npos);
  EXPECT_NE(problemOf("code/__torch__.py", "@torch.jit.script\n").find("line "), std::string::npos);
  EXPECT_NE(problemOf("code/__torch__.py", "  w : Tensor = torch.zeros(1)\n").find("holds code"), std::string::npos);
  EXPECT_NE(problemOf("code/__torch__.py", "  " + std::string(5000, 'a') + " : Tensor\n").find("holds code"),
            std::string::npos);
  EXPECT_NE(problemOf("", "", {{"code/__torch__/extra.py", "import os\n"}}).find("holds code"), std::string::npos);
  EXPECT_NE(problemOf("", "", {{"extra/model.json", "{}"}}).find("never writes"), std::string::npos);
  const std::string garbage = "PK\x03\x04 not a zip";
  EXPECT_NE(archiveCodeProblem(garbage.data(), garbage.size(), "g.pt").find("truncated or corrupt"), std::string::npos);
  EXPECT_NE(archiveCodeProblem("", 0, "e.pt").find("truncated or corrupt"), std::string::npos);
}
