#include "listereo/train/command_line.h"

#include <stdexcept>

namespace listereo::train {

bool CommandLine::next(std::string& arg) {
  while (++i_ < argc_) {
    arg = argv_[i_];
    if (arg.rfind("__", 0) != 0) return true;  // roslaunch's __name:= and __log:=
  }
  return false;
}

std::string CommandLine::value() {
  if (i_ + 1 >= argc_) throw std::invalid_argument(std::string(argv_[i_]) + " needs a value");
  return argv_[++i_];
}

std::pair<std::string, std::string> CommandLine::setting(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--set expects KEY=VALUE, got '" + text + "'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace listereo::train
