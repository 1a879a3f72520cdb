#pragma once
/// @file The signals a write can raise, turned into the errors they stand for.

namespace listereo::util {

/// Sets SIGXFSZ (a write past RLIMIT_FSIZE) and SIGPIPE (a write to a closed pipe or socket) to
/// ignored, process-wide: the write then fails with EFBIG / EPIPE and the writer's own error path
/// reports it (e.g. "checkpoint not saved: ... File too large"), instead of the process dying with a
/// half-written temporary. Every tool's main() calls it first; so does the nodelet when it is loaded.
void ignoreWriteSignals();

}  // namespace listereo::util
