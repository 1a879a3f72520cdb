#include "listereo/util/atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <filesystem>
#include <mutex>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace listereo::util {
namespace {

std::string reason(int err) { return std::strerror(err); }

std::string folderOf(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return folder.empty() ? "." : folder;
}

// The temporaries this process has in flight: a leftover with our own pid that is not among them is
// from an earlier process that had the same pid (containers start every run with the same pids).
std::mutex g_mutex;
std::set<std::string> g_in_flight;

void registerTemporary(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_in_flight.insert(path);
}
void unregisterTemporary(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_in_flight.erase(path);
}

bool isStale(pid_t pid, const std::string& path) {
  if (pid == ::getpid()) {
    std::lock_guard<std::mutex> lock(g_mutex);
    return g_in_flight.count(path) == 0;
  }
  // EPERM: alive under another user; 0: alive. Only "no such process" is dead.
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

// The pid of `entry` when it is `prefix` followed by digits only, else -1.
pid_t pidOfTemporary(const std::string& entry, const std::string& prefix) {
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0 || entry.size() - prefix.size() > 9)
    return -1;
  pid_t pid = 0;
  for (std::size_t i = prefix.size(); i < entry.size(); ++i) {
    if (entry[i] < '0' || entry[i] > '9') return -1;
    pid = pid * 10 + (entry[i] - '0');
  }
  return pid > 0 ? pid : -1;
}

// Removes a stale folder of AtomicFileByName, but only when it holds nothing other than what that writer
// puts there (one regular file named `file`, ours): anything else in it is not ours to remove. Opened
// with O_NOFOLLOW so that a folder swapped for a link is not entered.
bool removeTemporaryFolder(int parent, const char* name, const std::string& file) {
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return false;
  DIR* d = ::fdopendir(fd);
  if (!d) {
    ::close(fd);
    return false;
  }
  bool ours = true, has_file = false;
  while (const dirent* e = ::readdir(d)) {
    if (std::strcmp(e->d_name, ".") == 0 || std::strcmp(e->d_name, "..") == 0) continue;
    struct stat st {};
    has_file = file == e->d_name && ::fstatat(fd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) &&
               st.st_uid == ::geteuid();
    ours = ours && has_file;
  }
  const bool removed = ours && (!has_file || ::unlinkat(fd, file.c_str(), 0) == 0) &&
                       ::unlinkat(parent, name, AT_REMOVEDIR) == 0;
  ::closedir(d);
  return removed;
}

// Renames `from` onto `target`, then fsyncs the folder so that the rename itself is durable (a failure of
// that fsync leaves the new file in place, so it is not an error).
void renameOnto(const std::string& from, const std::string& target) {
  if (::rename(from.c_str(), target.c_str()) != 0) {
    const int err = errno;
    throw FileWriteError("cannot move " + from + " to " + target + ": " + reason(err) + "; " + target + " is unchanged");
  }
  const int dir = ::open(folderOf(target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace

std::string temporaryPathOf(const std::string& target) { return target + ".tmp." + std::to_string(::getpid()); }

int removeStaleTemporaries(const std::string& target) {
  const std::string folder = folderOf(target);
  const std::string name = std::filesystem::path(target).filename().string();
  const std::string prefix = name + ".tmp.";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return 0;  // the writer's own create then reports why
  DIR* d = ::fdopendir(dir);
  if (!d) {
    ::close(dir);
    return 0;
  }
  int removed = 0;
  while (const dirent* e = ::readdir(d)) {
    const pid_t pid = pidOfTemporary(e->d_name, prefix);
    struct stat st {};
    if (pid < 0 || ::fstatat(dir, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
    if (st.st_uid != ::geteuid() || !isStale(pid, target + (e->d_name + name.size())))
      continue;
    if (S_ISREG(st.st_mode))
      removed += ::unlinkat(dir, e->d_name, 0) == 0;
    else if (S_ISDIR(st.st_mode))
      removed += removeTemporaryFolder(dir, e->d_name, name);
    // A symlink or anything else is not ours to remove.
  }
  ::closedir(d);
  return removed;
}

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)), tmp_(temporaryPathOf(target_)) {
  removeStaleTemporaries(target_);
  registerTemporary(tmp_);  // before it exists: a concurrent cleanup in this process must not take it
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const int err = errno;
    unregisterTemporary(tmp_);
    done_ = true;  // nothing was created, or what is there is not ours to remove
    throw FileWriteError("cannot write " + target_ + ": cannot create " + tmp_ + ": " + reason(err) +
                         (err == EEXIST ? " (something else is there, left alone)" : ""));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_) ::unlink(tmp_.c_str());
  unregisterTemporary(tmp_);
}

void AtomicFile::fail(const std::string& step, int err) const {
  throw FileWriteError("cannot write " + target_ + ": " + step + ": " + reason(err) + "; " + target_ + " is unchanged");
}

void AtomicFile::write(const void* data, std::size_t size) {
  constexpr std::size_t kChunk = std::size_t{1} << 20;  // 1 MiB
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, p + done, std::min(kChunk, size - done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      fail("writing " + tmp_ + " failed after " + std::to_string(done) + " of " + std::to_string(size) + " bytes",
           n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicFile::sync(const char* step) {
  if (::fsync(fd_) != 0) fail(std::string(step) + " of " + tmp_ + " failed", errno);
}

void AtomicFile::rename() {
  renameOnto(tmp_, target_);
  done_ = true;
}

void AtomicFile::commit() {
  sync("fsync");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("closing " + tmp_ + " failed", errno);
  rename();
}

int AtomicFile::commitKeepingOpen() {
  sync("fsync");
  rename();
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

AtomicFileByName::AtomicFileByName(std::string target)
    : target_(std::move(target)), folder_(temporaryPathOf(target_)) {
  file_ = folder_ + "/" + std::filesystem::path(target_).filename().string();
  removeStaleTemporaries(target_);
  registerTemporary(folder_);
  if (::mkdir(folder_.c_str(), 0700) != 0) {
    const int err = errno;
    unregisterTemporary(folder_);
    done_ = true;
    throw FileWriteError("cannot write " + target_ + ": cannot create the folder " + folder_ + ": " + reason(err) +
                         (err == EEXIST ? " (something else is there, left alone)" : ""));
  }
}

AtomicFileByName::~AtomicFileByName() {
  if (!done_) {
    ::unlink(file_.c_str());
    ::rmdir(folder_.c_str());
  }
  unregisterTemporary(folder_);
}

void AtomicFileByName::commit() {
  const int fd = ::open(file_.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw FileWriteError("cannot write " + target_ + ": fsync of " + file_ + " failed: " + reason(err) + "; " +
                         target_ + " is unchanged");
  }
  ::close(fd);
  renameOnto(file_, target_);
  done_ = true;
  ::rmdir(folder_.c_str());
}

void writeFileAtomically(const std::string& path, const void* data, std::size_t size) {
  AtomicFile file(path);
  file.write(data, size);
  file.commit();
}

std::string fileInFolder(const std::string& folder, const std::string& name, const std::string& what) {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\0') != std::string::npos)
    throw std::invalid_argument(what + " \"" + name + "\" is not a plain file name (no '/', not . or ..): it would be " +
                                "written outside " + folder);
  return (std::filesystem::path(folder) / name).string();
}

void requireWritable(const std::string& path, const std::string& what) {
  const std::string folder = folderOf(path);
  const std::string why = what + " " + path + " cannot be written: its folder " + folder;
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) throw FileWriteError(why + ": " + reason(errno));
  if (!S_ISDIR(st.st_mode)) throw FileWriteError(why + " is not a folder");
  try {
    AtomicFile probe(path);  // removed again: never committed
  } catch (const FileWriteError& e) {
    throw FileWriteError(what + " " + path + " cannot be written: " + e.what());
  }
}

}  // namespace listereo::util
