#pragma once
/// @file The command line of the training tools (listereo_train, listereo_adapt): options with
/// values, `--set KEY=VALUE`, and roslaunch's own arguments (__name:=, __log:=) left out.

#include <string>
#include <utility>

namespace listereo::train {

class CommandLine {
 public:
  CommandLine(int argc, char** argv) : argc_(argc), argv_(argv) {}
  /// The next argument into `arg`, roslaunch's skipped; false after the last.
  bool next(std::string& arg);
  /// The argument after the current option, consumed. @throws std::invalid_argument "<option> needs a value"
  std::string value();
  /// The argument after the current one without consuming it; "" after the last.
  std::string peek() const { return i_ + 1 < argc_ ? argv_[i_ + 1] : ""; }
  /// "KEY=VALUE" as (KEY, VALUE). @throws std::invalid_argument naming `text`
  static std::pair<std::string, std::string> setting(const std::string& text);

 private:
  int argc_;
  char** argv_;
  int i_ = 0;  // the current argument
};

}  // namespace listereo::train
