#include "listereo/util/command_line.h"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace listereo::util {
namespace {

constexpr std::size_t kHelpColumn = 26;  // where the option descriptions start in --help

// roslaunch and rosrun hand a node `__name:=x`, `__log:=y`, remappings `a:=b` and `_param:=v`: ROS's.
bool isRosArgument(const std::string& a) {
  return a.rfind("__", 0) == 0 || (a.find(":=") != std::string::npos && a.rfind("-", 0) != 0);
}

// "  left" padded to the help column, then `text` (its further lines indented to the column).
void row(std::ostringstream& s, const std::string& left, const std::string& text) {
  s << left;
  if (text.empty()) {
    s << "\n";
    return;
  }
  if (left.size() + 1 >= kHelpColumn) s << "\n" << std::string(kHelpColumn, ' ');
  else s << std::string(kHelpColumn - left.size(), ' ');
  for (char c : text) {
    s << c;
    if (c == '\n') s << std::string(kHelpColumn, ' ');
  }
  s << "\n";
}

}  // namespace

CommandLine::CommandLine(std::string program, std::string synopsis, std::string about)
    : program_(std::move(program)), synopsis_(std::move(synopsis)), about_(std::move(about)) {}

CommandLine& CommandLine::option(const std::string& name, const std::string& metavar, const std::string& help,
                                 const std::string& default_text, Setter set) {
  Option o;
  o.name = name;
  o.metavar = metavar;
  o.help = help;
  o.default_text = default_text;
  o.set = std::move(set);
  options_.push_back(std::move(o));
  return *this;
}

CommandLine& CommandLine::option(const std::string& name, std::string& target, const std::string& metavar,
                                 const std::string& help) {
  return option(name, metavar, help, target, [&target](const std::string& v) { target = v; });
}

CommandLine& CommandLine::option(const std::string& name, int& target, const std::string& metavar, const std::string& help) {
  return option(name, metavar, help, std::to_string(target),
                [&target](const std::string& v) { target = static_cast<int>(parseInteger(v, INT_MIN, INT_MAX)); });
}

CommandLine& CommandLine::option(const std::string& name, long long& target, const std::string& metavar,
                                 const std::string& help) {
  return option(name, metavar, help, std::to_string(target), [&target](const std::string& v) { target = parseInteger(v); });
}

CommandLine& CommandLine::option(const std::string& name, double& target, const std::string& metavar,
                                 const std::string& help) {
  std::ostringstream d;
  d << target;
  return option(name, metavar, help, d.str(), [&target](const std::string& v) { target = parseNumber(v); });
}

CommandLine& CommandLine::repeated(const std::string& name, std::vector<std::string>& target, const std::string& metavar,
                                   const std::string& help) {
  return option(name, metavar, help + (help.empty() ? "" : "; ") + "repeatable", "",
                [&target](const std::string& v) { target.push_back(v); });
}

CommandLine& CommandLine::flag(const std::string& name, bool& target, const std::string& help) {
  option(name, "", help, "", [&target](const std::string&) { target = true; });
  options_.back().takes_value = false;
  return *this;
}

CommandLine& CommandLine::optionalValue(std::function<bool(const std::string&)> accepts) {
  options_.back().optional_value = std::move(accepts);
  return *this;
}

CommandLine& CommandLine::alias(const std::string& name, bool deprecated) {
  (deprecated ? options_.back().deprecated_names : options_.back().short_names).push_back(name);
  return *this;
}

CommandLine& CommandLine::positional(const std::string& metavar, const std::string& help, Setter set) {
  positional_metavar_ = metavar;
  positional_help_ = help;
  positional_ = std::move(set);
  return *this;
}

CommandLine& CommandLine::positional(const std::string& metavar, std::vector<std::string>& target,
                                     const std::string& help) {
  return positional(metavar, help, [&target](const std::string& v) { target.push_back(v); });
}

CommandLine& CommandLine::epilog(const std::string& text) {
  epilog_ = text;
  return *this;
}

const CommandLine::Option* CommandLine::find(const std::string& name, bool& deprecated) const {
  for (const auto& o : options_) {
    deprecated = false;
    if (o.name == name) return &o;
    for (const auto& s : o.short_names)
      if (s == name) return &o;
    deprecated = true;
    for (const auto& d : o.deprecated_names)
      if (d == name) return &o;
  }
  return nullptr;
}

void CommandLine::apply(const Option& o, const std::string& name, const std::string& value) const {
  try {
    o.set(value);
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    // A setter that names the option already (e.g. "--size 8: ...") is not prefixed again.
    throw UsageError(why.rfind(name, 0) == 0 || why.rfind(o.name, 0) == 0 ? why : name + " " + value + ": " + why);
  }
}

bool CommandLine::parse(const std::vector<std::string>& args, std::ostream& notes) {
  std::set<std::string> noted;
  bool only_positional = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (isRosArgument(a)) continue;
    const bool is_option = !only_positional && a.size() > 1 && a[0] == '-';
    if (!is_option) {
      if (!positional_) throw UsageError("unexpected argument \"" + a + "\" (options start with --)");
      try {
        positional_(a);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
      continue;
    }
    if (a == "--") {
      only_positional = true;
      continue;
    }
    if (a == "-h" || a == "--help") return false;
    const auto eq = a.rfind("--", 0) == 0 ? a.find('=') : std::string::npos;
    const std::string name = a.substr(0, eq);
    bool deprecated = false;
    const Option* o = find(name, deprecated);
    if (!o) throw UsageError("unknown option " + name + " (see --help)");
    if (deprecated && noted.insert(name).second)
      notes << program_ << ": " << name << " is deprecated, use " << o->name << "\n";
    if (!o->takes_value) {
      if (eq != std::string::npos) throw UsageError(name + " takes no value");
      apply(*o, name, "");
    } else if (eq != std::string::npos) {
      apply(*o, name, a.substr(eq + 1));
    } else if (o->optional_value) {
      const bool take = i + 1 < args.size() && args[i + 1].rfind("-", 0) != 0 && !isRosArgument(args[i + 1]) &&
                        o->optional_value(args[i + 1]);
      apply(*o, name, take ? args[++i] : "");
    } else {
      if (i + 1 >= args.size()) throw UsageError(name + ": missing value");
      apply(*o, name, args[++i]);
    }
  }
  return true;
}

std::optional<int> CommandLine::parseOrExit(int argc, char** argv, const std::function<void()>& check,
                                            std::ostream& out, std::ostream& err) {
  try {
    if (!parse(std::vector<std::string>(argv + 1, argv + argc), err)) {
      out << help();
      return 0;
    }
    if (check) check();
  } catch (const std::invalid_argument& e) {
    return usageError(e.what(), err);
  }
  return std::nullopt;
}

int CommandLine::usageError(const std::string& message, std::ostream& err) const {
  err << program_ << ": " << message << "\n" << usageLine() << "\n(" << program_ << " --help lists every option)\n";
  return 2;
}

std::string CommandLine::help() const {
  std::ostringstream s;
  s << usageLine() << "\n";
  // A raw-string `about` may start on the line after its R"( .
  const std::string about = !about_.empty() && about_[0] == '\n' ? about_.substr(1) : about_;
  if (!about.empty()) s << about << (about.back() == '\n' ? "" : "\n");
  if (positional_) row(s, "  " + positional_metavar_, positional_help_);
  s << "options:\n";
  bool any_deprecated = false;
  for (const auto& o : options_) {
    std::string left = "  ";
    for (const auto& n : o.short_names) left += n + ", ";
    left += o.name;
    if (o.takes_value) left += o.optional_value ? " [" + o.metavar + "]" : " " + o.metavar;
    std::string text = o.help;
    if (!o.default_text.empty()) text += (text.empty() ? "" : " ") + std::string("(default: ") + o.default_text + ")";
    row(s, left, text);
    any_deprecated = any_deprecated || !o.deprecated_names.empty();
  }
  row(s, "  -h, --help", "print this help and exit");
  if (any_deprecated)
    s << "Older spellings (--under_score) still work, with a note on stderr; use the --dash-case ones above.\n";
  if (!epilog_.empty()) s << epilog_ << (epilog_.back() == '\n' ? "" : "\n");
  return s.str();
}

long long parseInteger(const std::string& text, long long lo, long long hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw std::invalid_argument("expected an integer");
  if (v < lo || v > hi) throw std::invalid_argument("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

double parseNumber(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);  // out of range: +-HUGE_VAL, not finite
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) throw std::invalid_argument("expected a number");
  return v;
}

std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, separator);)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string dashCase(std::string name) {
  for (char& c : name)
    if (c == '_') c = '-';
  return name;
}

}  // namespace listereo::util
