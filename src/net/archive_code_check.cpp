#include "listereo/net/archive_code_check.h"

#include <algorithm>
#include <memory>
#include <regex>
#include <vector>

#include <caffe2/serialize/in_memory_adapter.h>
#include <caffe2/serialize/inline_container.h>

namespace listereo::net {
namespace {

// The line shapes of OutputArchive's class files (models/listereo_lite.pt has no other):
//   class Module(Module):
//     __parameters__ = ["weight", "bias", ]      (and __buffers__, __annotations__ = [])
//     __annotations__["0"] = __torch__.___torch_mangle_6.Module
//     weight : Tensor
// A type is a dotted name with optional [..] arguments: no call, no operator, no statement.
const std::regex& declaration() {
  static const std::string name = R"([A-Za-z_][A-Za-z0-9_]*)";
  static const std::string type = R"([A-Za-z_][A-Za-z0-9_.]*(\[[A-Za-z0-9_., \[\]]*\])?)";
  static const std::string strings = R"(\[("[A-Za-z0-9_./]*", )*\])";
  static const std::regex re("class " + name + R"(\(Module\):)" + "|" +             //
                             "  __(parameters|buffers)__ = " + strings + "|" +      //
                             "  __annotations__ = \\[\\]" + "|" +                   //
                             R"(  __annotations__\["[A-Za-z0-9_./]*"\] = )" + type + "|" +  //
                             "  " + name + " : " + type + "|");
  return re;
}

// The entries of an archive below its top folder, other than code/: what OutputArchive writes.
bool knownDataEntry(const std::string& rest) {
  static const std::regex re(R"(data\.pkl|constants\.pkl|version|byteorder|\.data/version|\.data/serialization_id|data/[0-9]+)");
  return std::regex_match(rest, re);
}

// [characters]: the longest line OutputArchive writes is a few hundred (a list of buffer names).
constexpr std::size_t kMaxLine = 2000;

std::string excerpt(const std::string& line) {
  std::string out;
  for (const char c : line.substr(0, 60)) out += (c >= 32 && c < 127) ? c : '?';
  return out + (line.size() > 60 ? "..." : "");
}

}  // namespace

std::string archiveCodeProblem(const void* bytes, std::size_t size, const std::string& what) {
  std::unique_ptr<caffe2::serialize::PyTorchStreamReader> reader;
  std::vector<std::string> records;
  try {
    reader = std::make_unique<caffe2::serialize::PyTorchStreamReader>(
        std::make_shared<caffe2::serialize::MemoryReadAdapter>(bytes, static_cast<off_t>(size)));
    records = reader->getAllRecords();
  } catch (const std::exception& e) {
    const std::string m = e.what();
    return what + " is truncated or corrupt (not a readable archive: " + excerpt(m.substr(0, m.find('\n'))) + ")";
  }
  for (const std::string& record : records) {
    // getAllRecords() gives the names below the archive's top folder.
    if (knownDataEntry(record)) continue;
    const bool code = record.rfind("code/", 0) == 0;
    if (code && record.size() > 14 && record.compare(record.size() - 10, 10, ".debug_pkl") == 0) continue;  // source ranges, data
    if (!code || record.size() < 8 || record.compare(record.size() - 3, 3, ".py") != 0)
      return what + " holds an entry this package never writes ('" + excerpt(record) +
             "'): refused, a model file must hold only weights and their description";
    std::string text;
    try {
      const auto [data, n] = reader->getRecord(record);
      text.assign(static_cast<const char*>(data.get()), n);
    } catch (const std::exception&) {
      return what + " is truncated or corrupt (cannot read its entry '" + excerpt(record) + "')";
    }
    std::size_t start = 0;
    for (int line_no = 1; start <= text.size(); ++line_no) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      const std::string line = text.substr(start, end - start);
      // Long lines are refused before the regex, whose backtracking recurses per character.
      if (line.size() > kMaxLine || !std::regex_match(line, declaration()))
        return what + " holds code (" + excerpt(record) + ", line " + std::to_string(line_no) + ": '" + excerpt(line) +
               "'): refused without loading it, since loading would run it. The files listereo writes declare "
               "attributes only: this one was changed after it was written (README, \"Reliability\")";
      start = end + 1;
    }
  }
  return "";
}

}  // namespace listereo::net
