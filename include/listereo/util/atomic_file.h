#pragma once
/// @file Every file the tools write goes through here: its bytes go to a temporary beside the target
/// that this process creates itself (O_CREAT | O_EXCL | O_NOFOLLOW: a planted file or symlink there is
/// never followed, truncated or reused), are written with checked writes and fsync'ed, and the temporary
/// is renamed over the target. A target that is itself a symlink is replaced by the rename (the link
/// goes, its target is untouched). Temporaries a dead process left behind are removed first.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace listereo::util {

/// Why a file could not be written; what() names the file, the step and the system's reason.
struct FileWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The temporary of `target` for this process: `target` + ".tmp.<pid>".
std::string temporaryPathOf(const std::string& target);

/// Removes the temporaries `target` + ".tmp.<pid>" that a process no longer running left behind (kill -9,
/// a signal, a power cut; or an earlier process with this process's pid, as in containers): a regular
/// file, or a folder of AtomicFileByName holding nothing but its one file; only those owned by this
/// user, never a symlink, never one of a live process. Returns how many were removed. Called by the
/// writers below before they create their own.
int removeStaleTemporaries(const std::string& target);

/// One file being written: the temporary is created by the constructor, written by write(), renamed
/// onto the target by commit(); destroyed without commit() it is removed and the target keeps its
/// previous content. @throws FileWriteError from every step, naming the target and the temporary.
class AtomicFile {
 public:
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Checked, in 1 MiB calls: a failure part-way (ENOSPC, EFBIG) surfaces at the write that hits it.
  void write(const void* data, std::size_t size);
  void write(const std::string& bytes) { write(bytes.data(), bytes.size()); }
  /// fsync, close, rename onto the target, fsync of the folder.
  void commit();
  /// As commit(), but the descriptor stays open, positioned at the end, and the caller owns it (an
  /// append-only log goes on writing to the file it just replaced).
  int commitKeepingOpen();

  /// The temporary's descriptor, for writers that format through a FILE* (fdopen of a dup()) before commit().
  int descriptor() const { return fd_; }
  const std::string& target() const { return target_; }
  const std::string& temporaryPath() const { return tmp_; }

 private:
  void sync(const char* step);
  void rename();
  [[noreturn]] void fail(const std::string& step, int err) const;

  std::string target_, tmp_;
  int fd_ = -1;
  bool done_ = false;
};

/// For writers that can only open a file by name (rosbag::Bag): they write path() =
/// `target.tmp.<pid>/<file name>`, in a folder this process creates with mode 0700 (mkdir fails on
/// anything already there and follows no link, and nobody else can plant a file inside it); commit()
/// fsyncs that file, renames it onto the target and removes the folder; destroyed without commit()
/// both are removed. @throws FileWriteError
class AtomicFileByName {
 public:
  explicit AtomicFileByName(std::string target);
  ~AtomicFileByName();
  AtomicFileByName(const AtomicFileByName&) = delete;
  AtomicFileByName& operator=(const AtomicFileByName&) = delete;

  const std::string& path() const { return file_; }
  void commit();

 private:
  std::string target_, folder_, file_;
  bool done_ = false;
};

/// Writes `size` bytes to `path` through an AtomicFile. @throws FileWriteError
void writeFileAtomically(const std::string& path, const void* data, std::size_t size);
inline void writeFileAtomically(const std::string& path, const std::string& bytes) {
  writeFileAtomically(path, bytes.data(), bytes.size());
}

/// `folder`/`name` for a file name the user gave (a list's, a run's): @throws std::invalid_argument naming
/// `what` and `name` unless it is one plain file name (not empty, no '/', not "." or ".."), so that it
/// cannot write outside `folder`.
std::string fileInFolder(const std::string& folder, const std::string& name, const std::string& what);

/// For start-up checks of an output written much later (minutes into a run): throws FileWriteError,
/// naming `what`, `path` and the reason, unless `path` can be written the way AtomicFile writes it (its
/// folder exists, and a temporary can be created there: one is created and removed; stale ones of dead
/// processes go too). `path` itself is not touched.
void requireWritable(const std::string& path, const std::string& what);

}  // namespace listereo::util
