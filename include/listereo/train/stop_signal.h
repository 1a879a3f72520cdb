#pragma once
/// @file SIGINT / SIGTERM as a stop request that the training loop polls between steps, so an
/// interrupted run writes a checkpoint before it exits. A second signal of the same kind takes
/// the default action (kills the process), for a run that hangs.

namespace listereo::train {

class StopSignal {
 public:
  /// Installs the handler for SIGINT and SIGTERM (idempotent).
  static void install();
  /// Restores the default handlers.
  static void uninstall();
  /// True once a signal arrived or request() was called.
  static bool requested();
  /// The signal that asked to stop (SIGINT, SIGTERM), or 0 (none, or request()).
  static int signal();
  /// A stop request from inside the process (e.g. a test, or an error on another thread).
  static void request();
  /// Forgets a previous request (a new run in the same process).
  static void reset();
};

}  // namespace listereo::train
