// listereo_bench: runs the registered benchmarks and prints one JSON object per line.
//   listereo_bench --list              names and descriptions
//   listereo_bench [NAME...]           the named ones (a trailing * matches a prefix); all by default
//   options: --runs N (default 50), --data DIR (default: the package's test/fixtures)
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "bench_registry.h"
#include "listereo/util/command_line.h"
#include "listereo/util/package_paths.h"
#include "listereo/util/write_signals.h"

using listereo::bench::registry;

namespace {

bool matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') return name.rfind(pattern.substr(0, pattern.size() - 1), 0) == 0;
  return pattern == name;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::bench::Context ctx;
  std::vector<std::string> patterns;
  bool list = false;
  listereo::util::CommandLine cl("listereo_bench", "[--list] [--runs N] [--data DIR] [NAME|PREFIX*]...",
                                 "Runs the registered benchmarks and prints one JSON object per line.");
  cl.positional("NAME|PREFIX*", patterns, "the benchmarks to run (a trailing * matches a prefix); all by default");
  cl.flag("--list", list, "print the benchmarks' names and descriptions and exit");
  cl.option("--runs", "N", "timed runs per benchmark", std::to_string(ctx.runs),
            [&](const std::string& v) { ctx.runs = static_cast<int>(listereo::util::parseInteger(v, 1, 1000000)); });
  cl.option("--data", ctx.data_dir, "DIR", "the KITTI frames (default: the package's test/fixtures)");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  if (ctx.data_dir.empty()) ctx.data_dir = listereo::util::packageFile("test/fixtures");  // the package's (run-time lookup)
  if (list) {
    for (const auto& b : registry()) std::cout << b.name << "\t" << b.description << "\n";
    return 0;
  }
  int ran = 0, failed = 0;
  for (const auto& b : registry()) {
    bool selected = patterns.empty();
    for (const auto& p : patterns) selected = selected || matches(p, b.name);
    if (!selected) continue;
    ++ran;
    try {
      std::cout << b.run(ctx).json() << std::endl;
    } catch (const std::exception& e) {
      std::cerr << b.name << ": " << e.what() << "\n";
      ++failed;
    }
  }
  if (ran == 0) {
    std::cerr << "no benchmark matches; see --list\n";
    return 2;
  }
  return failed ? 1 : 0;
}
