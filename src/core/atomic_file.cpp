#include "listereo/core/atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <unistd.h>

namespace listereo {
namespace {

std::string reason(int err) { return std::strerror(err); }

// Closes and removes the temporary unless released; keeps errno of the failure that matters.
struct Temporary {
  std::string path;
  int fd = -1;
  bool keep = false;
  ~Temporary() {
    if (fd >= 0) ::close(fd);
    if (!keep) ::unlink(path.c_str());
  }
};

}  // namespace

void writeFileAtomically(const std::string& path, const void* data, std::size_t size) {
  // Same folder as the target, so that the rename is atomic on POSIX file systems.
  Temporary tmp{path + ".tmp." + std::to_string(::getpid())};
  tmp.fd = ::open(tmp.path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (tmp.fd < 0) {
    const int err = errno;
    tmp.keep = true;  // nothing was created (or it is not ours to remove)
    throw FileWriteError("cannot write " + path + ": cannot create " + tmp.path + ": " + reason(err));
  }
  // 1 MiB per call: a failure part-way (ENOSPC, EFBIG) surfaces at the write that hits it.
  constexpr std::size_t kChunk = std::size_t{1} << 20;
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(tmp.fd, p + done, std::min(kChunk, size - done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      throw FileWriteError("cannot write " + path + ": writing " + tmp.path + " failed after " + std::to_string(done) +
                           " of " + std::to_string(size) + " bytes: " + reason(err) + "; " + path +
                           " is unchanged");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(tmp.fd) != 0) {
    const int err = errno;
    throw FileWriteError("cannot write " + path + ": fsync of " + tmp.path + " failed: " + reason(err) + "; " + path +
                         " is unchanged");
  }
  const int fd = tmp.fd;
  tmp.fd = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    throw FileWriteError("cannot write " + path + ": closing " + tmp.path + " failed: " + reason(err) + "; " + path +
                         " is unchanged");
  }
  if (::rename(tmp.path.c_str(), path.c_str()) != 0) {
    const int err = errno;
    throw FileWriteError("cannot move " + tmp.path + " to " + path + ": " + reason(err) + "; " + path +
                         " is unchanged");
  }
  tmp.keep = true;
  // Make the rename itself durable; a failure here leaves the new file in place, so it is not an error.
  std::string folder = std::filesystem::path(path).parent_path().string();
  if (folder.empty()) folder = ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace listereo
