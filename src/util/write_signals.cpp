#include "listereo/util/write_signals.h"

#include <csignal>

namespace listereo::util {

void ignoreWriteSignals() {
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
}

}  // namespace listereo::util
