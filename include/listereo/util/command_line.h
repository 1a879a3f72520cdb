#pragma once
/// @file The command line of every listereo tool, one convention for all: GNU long options in
/// dash-case (`--max-frames 5` or `--max-frames=5`), `-h`/`--help` printing every option with its
/// default (exit 0), an unknown option or a bad value a usage error that names it (exit 2, with a
/// hint), older spellings kept as aliases (a deprecated one prints a one-line note on stderr), and
/// roslaunch's own arguments (`__name:=x`, remappings and `_param:=value`) left to ROS.
///
///   CommandLine cl("listereo_project", "[options]", "Projects one KITTI frame into the left camera.");
///   cl.option("--out", out_dir, "DIR", "where to write the PNGs");
///   if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;

#include <climits>
#include <functional>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace listereo::util {

/// A command line the tool cannot run: its message names the option or argument.
struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class CommandLine {
 public:
  /// Sets a value from its text. @throws std::invalid_argument saying why the text is wrong
  using Setter = std::function<void(const std::string& text)>;

  /// @param synopsis what follows the program name on the usage line, e.g. "BAG... --out FILE [options]"
  CommandLine(std::string program, std::string synopsis, std::string about = "");

  /// `--name VALUE`; `default_text` is shown in --help ("" = none shown).
  CommandLine& option(const std::string& name, const std::string& metavar, const std::string& help,
                      const std::string& default_text, Setter set);
  CommandLine& option(const std::string& name, std::string& target, const std::string& metavar, const std::string& help);
  CommandLine& option(const std::string& name, int& target, const std::string& metavar, const std::string& help);
  CommandLine& option(const std::string& name, long long& target, const std::string& metavar, const std::string& help);
  CommandLine& option(const std::string& name, double& target, const std::string& metavar, const std::string& help);
  /// Repeatable: every use appends one value.
  CommandLine& repeated(const std::string& name, std::vector<std::string>& target, const std::string& metavar,
                        const std::string& help);
  /// `--name` alone sets `target`.
  CommandLine& flag(const std::string& name, bool& target, const std::string& help);
  /// The last option's value may be left out: the next argument is its value only when it does not
  /// start with '-' and `accepts` it; otherwise the option's setter gets "".
  CommandLine& optionalValue(std::function<bool(const std::string&)> accepts);
  /// Another spelling of the last option: a short one (`-o`, shown in --help) or, with
  /// `deprecated`, an old one (`--max_frames`) that still works and prints a note on stderr.
  CommandLine& alias(const std::string& name, bool deprecated = true);
  /// The arguments that are not options, in order; without one, such an argument is an error.
  CommandLine& positional(const std::string& metavar, const std::string& help, Setter set);
  CommandLine& positional(const std::string& metavar, std::vector<std::string>& target, const std::string& help);
  /// Text after the option list (subcommands, notes, examples).
  CommandLine& epilog(const std::string& text);

  /// Parses the arguments after the program name; notes (deprecated spellings) go to `notes`.
  /// @returns false when --help or -h was given (nothing after it is read)
  /// @throws UsageError naming the unknown option, the missing or bad value, the stray argument
  bool parse(const std::vector<std::string>& args, std::ostream& notes = std::cerr);
  /// For main(): parses argv, then runs `check` (further usage checks: throw UsageError or
  /// std::invalid_argument). @returns 0 after printing --help to `out`, 2 after printing a usage
  /// error with a hint to `err`, nullopt when the tool should run
  std::optional<int> parseOrExit(int argc, char** argv, const std::function<void()>& check = {},
                                 std::ostream& out = std::cout, std::ostream& err = std::cerr);
  /// Prints `message` as parseOrExit prints a usage error. @returns 2 (the exit code)
  int usageError(const std::string& message, std::ostream& err = std::cerr) const;

  /// The --help text: the usage line, `about` (a ROS node's parameters), every option with its default, the epilog.
  std::string help() const;
  /// "usage: PROGRAM SYNOPSIS"
  std::string usageLine() const { return "usage: " + program_ + (synopsis_.empty() ? "" : " " + synopsis_); }
  const std::string& program() const { return program_; }

 private:
  struct Option {
    std::string name, metavar, help, default_text;
    Setter set;
    bool takes_value = true;
    std::function<bool(const std::string&)> optional_value;  // set: the value may be left out
    std::vector<std::string> short_names, deprecated_names;
  };
  const Option* find(const std::string& name, bool& deprecated) const;
  void apply(const Option& o, const std::string& name, const std::string& value) const;

  std::string program_, synopsis_, about_, epilog_;
  std::vector<Option> options_;
  std::string positional_metavar_, positional_help_;
  Setter positional_;
};

/// "12" -> 12. @throws std::invalid_argument "expected an integer" or "must be in [lo, hi]"
long long parseInteger(const std::string& text, long long lo = LLONG_MIN, long long hi = LLONG_MAX);
/// "0.5" -> 0.5 (finite only). @throws std::invalid_argument "expected a number"
double parseNumber(const std::string& text);
/// "a,b,,c" -> {a, b, c}
std::vector<std::string> splitList(const std::string& text, char separator = ',');
/// "max_frames" -> "max-frames"
std::string dashCase(std::string name);

}  // namespace listereo::util
