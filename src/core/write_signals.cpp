#include "listereo/core/write_signals.h"

#include <csignal>

namespace listereo {

void ignoreWriteSignals() {
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
}

}  // namespace listereo
