#pragma once
/// @file Replacing a file the user owns whole or not at all: the bytes go to a temporary in the
/// same folder with checked writes, are fsync'ed, and the temporary is renamed over the target.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace listereo {

/// Why a file could not be written; what() names the file, the step and the system's reason.
struct FileWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Writes `size` bytes to `path` atomically: `path` + ".tmp.<pid>" is written in chunks (each
/// write's result checked, so a full disk or a file-size limit mid-stream is caught), fsync'ed,
/// closed and renamed onto `path`. On any failure the temporary is removed and `path` keeps its
/// previous content. @throws FileWriteError
void writeFileAtomically(const std::string& path, const void* data, std::size_t size);

}  // namespace listereo
