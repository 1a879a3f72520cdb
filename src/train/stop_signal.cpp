#include "listereo/train/stop_signal.h"

#include <atomic>
#include <csignal>

namespace listereo::train {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the handler may only touch lock-free atomics");

extern "C" void onStopSignal(int sig) {
  g_signal.store(sig);
  g_requested.store(true);
  std::signal(sig, SIG_DFL);  // the next one of this kind is not caught: Ctrl-C twice kills
}

void setHandler(int sig, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // blocking reads of a bag or socket resume rather than fail
  sigaction(sig, &sa, nullptr);
}

}  // namespace

void StopSignal::install() {
  setHandler(SIGINT, onStopSignal);
  setHandler(SIGTERM, onStopSignal);
}

void StopSignal::uninstall() {
  setHandler(SIGINT, SIG_DFL);
  setHandler(SIGTERM, SIG_DFL);
}

bool StopSignal::requested() { return g_requested.load(); }
int StopSignal::signal() { return g_signal.load(); }
void StopSignal::request() { g_requested.store(true); }

void StopSignal::reset() {
  g_signal.store(0);
  g_requested.store(false);
}

}  // namespace listereo::train
