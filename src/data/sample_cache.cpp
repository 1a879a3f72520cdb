#include "listereo/data/sample_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "listereo/data/scan_rings.h"
#include "listereo/util/atomic_file.h"

namespace listereo::data {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'L', 'S', 'T', 'C', 'A', 'C', 'H', 'E'};
constexpr char kEndMagic[8] = {'L', 'S', 'T', 'C', '-', 'E', 'N', 'D'};
constexpr std::uint32_t kVersion = 2;  // 2: the rings map
constexpr std::uint32_t kByteOrder = 0x01020304;  // a cache is read on the machine that wrote it
constexpr std::uint64_t kFooterBytes = 8 + 8 + sizeof kEndMagic;

// How a depth map is stored: most LiDAR maps hold a few percent of valid pixels.
enum class MapKind : std::uint8_t { kNone = 0, kDense = 1, kSparse = 2 };

// The rings map on disk: ring + 1 at a return, 0 where there is none (kNoRing in memory), as float, so that it
// is stored as sparsely as a depth map. Format 2 has always stored it so: an older cache reads the same.
cv::Mat ringsOnDisk(const cv::Mat& rings) {
  cv::Mat out;
  rings.convertTo(out, CV_32FC1, 1.0, 1.0);
  out.setTo(0.f, rings == kNoRing);
  return out;
}

cv::Mat ringsFromDisk(const cv::Mat& stored) {
  cv::Mat out;
  stored.convertTo(out, CV_16UC1, 1.0, -1.0);
  out.setTo(kNoRing, stored == 0.f);
  return out;
}

std::uint64_t fnv1a64(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// Through an AtomicFile (util/atomic_file.h), buffered: the cache appears whole or not at all, and a
// file planted at the temporary's name is not followed.
class Writer {
 public:
  explicit Writer(const std::string& path) : file_(path) {}
  template <class T>
  void put(const T& v) { bytes(&v, sizeof v); }
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    buffer_.insert(buffer_.end(), c, c + n);
    offset_ += n;
    if (buffer_.size() >= kBufferBytes) flush();
  }
  void image(const cv::Mat& m) {
    for (int r = 0; r < m.rows; ++r) bytes(m.ptr(r), m.cols * m.elemSize());  // rows: m may be a view
  }
  void depthMap(const cv::Mat& m) {
    if (m.empty()) return put(MapKind::kNone);
    std::vector<std::uint32_t> index;
    std::vector<float> value;
    for (int r = 0; r < m.rows; ++r) {
      const float* p = m.ptr<float>(r);
      for (int c = 0; c < m.cols; ++c)
        if (p[c] != 0.f) {
          index.push_back(static_cast<std::uint32_t>(r * m.cols + c));
          value.push_back(p[c]);
        }
    }
    if (index.size() * 2 < m.total()) {
      put(MapKind::kSparse);
      put(static_cast<std::uint64_t>(index.size()));
      bytes(index.data(), index.size() * sizeof(std::uint32_t));
      bytes(value.data(), value.size() * sizeof(float));
    } else {
      put(MapKind::kDense);
      image(m);
    }
  }
  std::uint64_t offset() const { return offset_; }
  void finish() {
    flush();
    file_.commit();
  }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{4} << 20;  // 4 MiB
  void flush() {
    file_.write(buffer_.data(), buffer_.size());
    buffer_.clear();
  }
  util::AtomicFile file_;
  std::vector<char> buffer_;
  std::uint64_t offset_ = 0;
};

}  // namespace

struct SampleCache::File {
  std::string path, key;
  int fd = -1;
  std::vector<std::uint64_t> offsets;  ///< record starts, plus the index offset as the end of the last

  ~File() {
    if (fd >= 0) ::close(fd);
  }
  [[noreturn]] void corrupt(const std::string& why) const {
    throw std::runtime_error("sample cache " + path + ": " + why + " (delete it to rebuild)");
  }
  void readAt(std::uint64_t offset, void* dst, std::size_t n) const {
    auto* p = static_cast<char*>(dst);
    while (n > 0) {
      const ssize_t got = ::pread(fd, p, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) corrupt("truncated or unreadable");
      p += got;
      n -= static_cast<std::size_t>(got);
      offset += static_cast<std::uint64_t>(got);
    }
  }
  template <class T>
  T getAt(std::uint64_t& offset) const {
    T v;
    readAt(offset, &v, sizeof v);
    offset += sizeof v;
    return v;
  }
};

std::string fileIdentity(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  struct stat st{};
  if (ec || ::stat(abs.c_str(), &st) != 0)
    throw std::runtime_error("cannot stat " + path + ": " + std::strerror(errno));
  const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
  return "path=" + fs::weakly_canonical(abs).string() + " size=" + std::to_string(st.st_size) +
         " mtime_ns=" + std::to_string(mtime_ns);
}

std::string cacheFileName(const std::string& source_path) {
  const fs::path abs = fs::weakly_canonical(fs::absolute(source_path));
  char hash[9];
  std::snprintf(hash, sizeof hash, "%08x", static_cast<unsigned>(fnv1a64(abs.string()) & 0xffffffffu));
  return abs.stem().string() + "-" + hash + ".samples";
}

SampleCache::SampleCache(std::shared_ptr<const File> file) : file_(std::move(file)) {}

SampleCache SampleCache::open(const std::string& path) {
  auto f = std::make_shared<File>();
  f->path = path;
  f->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f->fd < 0) throw std::runtime_error("sample cache " + path + ": cannot open: " + std::strerror(errno));
  struct stat st{};
  if (::fstat(f->fd, &st) != 0) f->corrupt("cannot stat");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size < sizeof kMagic + 8 + 8 + kFooterBytes) f->corrupt("not a sample cache (too short)");

  std::uint64_t at = 0;
  char magic[8];
  f->readAt(at, magic, sizeof magic);
  at += sizeof magic;
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) f->corrupt("not a sample cache");
  if (f->getAt<std::uint32_t>(at) != kVersion) f->corrupt("written by another format version");
  if (f->getAt<std::uint32_t>(at) != kByteOrder) f->corrupt("written on a machine of another byte order");
  const auto key_len = f->getAt<std::uint64_t>(at);
  if (key_len > size) f->corrupt("bad key length");
  f->key.resize(key_len);
  f->readAt(at, f->key.data(), key_len);

  std::uint64_t foot = size - kFooterBytes;
  const auto count = f->getAt<std::uint64_t>(foot);
  const auto index_offset = f->getAt<std::uint64_t>(foot);
  f->readAt(foot, magic, sizeof magic);
  if (std::memcmp(magic, kEndMagic, sizeof magic) != 0) f->corrupt("incomplete (no end marker)");
  if (index_offset + count * 8 + kFooterBytes != size) f->corrupt("bad index");
  f->offsets.resize(count + 1);
  f->readAt(index_offset, f->offsets.data(), count * 8);
  f->offsets[count] = index_offset;
  for (std::size_t i = 0; i < count; ++i)
    if (f->offsets[i] >= f->offsets[i + 1]) f->corrupt("bad index");
  return SampleCache(std::move(f));
}

SampleCache SampleCache::openOrBuild(const std::string& file, const std::string& key, const Producer& producer,
                                     bool* rebuilt) {
  if (fs::exists(file)) {
    try {
      SampleCache cache = open(file);
      if (cache.key() == key) {
        if (rebuilt) *rebuilt = false;
        return cache;
      }
    } catch (const std::runtime_error&) {
      // An unusable cache is rebuilt like a stale one.
    }
  }
  if (const fs::path dir = fs::path(file).parent_path(); !dir.empty()) fs::create_directories(dir);
  // The temporary is per process: data-parallel ranks on one machine may build the same cache at once.
  {
    Writer w(file);
    w.bytes(kMagic, sizeof kMagic);
    w.put(kVersion);
    w.put(kByteOrder);
    w.put(static_cast<std::uint64_t>(key.size()));
    w.bytes(key.data(), key.size());
    std::vector<std::uint64_t> offsets;
    producer([&](const TrainingSample& s) {
      if (s.left.type() != CV_8UC3 || s.right.type() != CV_8UC3 || s.right.size() != s.left.size() ||
          s.sparse.type() != CV_32FC1 || s.sparse.size() != s.left.size() ||
          (s.hasGroundTruth() && (s.gt.type() != CV_32FC1 || s.gt.size() != s.left.size())) ||
          (!s.rings.empty() && (s.rings.type() != CV_16UC1 || s.rings.size() != s.left.size())))
        throw std::invalid_argument("sample cache " + file + ": sample at stamp " + std::to_string(s.stamp_ns) +
                                    " has images of mixed sizes or types");
      offsets.push_back(w.offset());
      w.put(static_cast<std::int64_t>(s.stamp_ns));
      for (double v : {s.camera.fx, s.camera.fy, s.camera.cx, s.camera.cy, s.camera.baseline, s.camera.doffs}) w.put(v);
      w.put(static_cast<std::int32_t>(s.left.rows));
      w.put(static_cast<std::int32_t>(s.left.cols));
      w.image(s.left);
      w.image(s.right);
      w.depthMap(s.sparse);
      w.depthMap(s.gt);
      w.depthMap(s.rings.empty() ? cv::Mat() : ringsOnDisk(s.rings));
    });
    const std::uint64_t index_offset = w.offset();
    w.bytes(offsets.data(), offsets.size() * sizeof(std::uint64_t));
    w.put(static_cast<std::uint64_t>(offsets.size()));
    w.put(index_offset);
    w.bytes(kEndMagic, sizeof kEndMagic);
    w.finish();
  }
  if (rebuilt) *rebuilt = true;
  return open(file);
}

std::size_t SampleCache::size() const { return file_->offsets.size() - 1; }
const std::string& SampleCache::key() const { return file_->key; }
const std::string& SampleCache::path() const { return file_->path; }

TrainingSample SampleCache::read(std::size_t i) const {
  if (i >= size())
    throw std::out_of_range("sample cache " + path() + ": sample " + std::to_string(i) + " of " + std::to_string(size()));
  const File& f = *file_;
  std::uint64_t at = f.offsets[i];
  TrainingSample s;
  s.stamp_ns = f.getAt<std::int64_t>(at);
  for (double* v : {&s.camera.fx, &s.camera.fy, &s.camera.cx, &s.camera.cy, &s.camera.baseline, &s.camera.doffs})
    *v = f.getAt<double>(at);
  const auto rows = f.getAt<std::int32_t>(at), cols = f.getAt<std::int32_t>(at);
  s.camera.size = {cols, rows};
  if (rows <= 0 || cols <= 0 || static_cast<std::uint64_t>(rows) * cols * 6 > f.offsets[i + 1] - f.offsets[i])
    f.corrupt("bad image size in sample " + std::to_string(i));
  const auto image = [&](cv::Mat& m) {
    m.create(rows, cols, CV_8UC3);
    f.readAt(at, m.data, m.total() * m.elemSize());
    at += m.total() * m.elemSize();
  };
  const auto depthMap = [&](cv::Mat& m) {
    const auto kind = static_cast<MapKind>(f.getAt<std::uint8_t>(at));
    if (kind == MapKind::kNone) return;
    m = cv::Mat::zeros(rows, cols, CV_32FC1);
    if (kind == MapKind::kDense) {
      f.readAt(at, m.data, m.total() * sizeof(float));
      at += m.total() * sizeof(float);
      return;
    }
    if (kind != MapKind::kSparse) f.corrupt("bad depth map in sample " + std::to_string(i));
    const auto n = f.getAt<std::uint64_t>(at);
    if (n > m.total()) f.corrupt("bad depth map in sample " + std::to_string(i));
    std::vector<std::uint32_t> index(n);
    std::vector<float> value(n);
    f.readAt(at, index.data(), n * sizeof(std::uint32_t));
    at += n * sizeof(std::uint32_t);
    f.readAt(at, value.data(), n * sizeof(float));
    at += n * sizeof(float);
    auto* dst = m.ptr<float>();
    for (std::size_t k = 0; k < n; ++k) {
      if (index[k] >= m.total()) f.corrupt("bad depth map in sample " + std::to_string(i));
      dst[index[k]] = value[k];
    }
  };
  image(s.left);
  image(s.right);
  depthMap(s.sparse);
  if (s.sparse.empty()) f.corrupt("sample " + std::to_string(i) + " has no sparse depth");
  depthMap(s.gt);
  cv::Mat rings;
  depthMap(rings);
  if (!rings.empty()) s.rings = ringsFromDisk(rings);
  if (at != f.offsets[i + 1]) f.corrupt("sample " + std::to_string(i) + " has the wrong length");
  return s;
}

}  // namespace listereo::data
