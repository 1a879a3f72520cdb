// listereo_bench: runs the registered benchmarks and prints one JSON object per line.
//   listereo_bench --list              names and descriptions
//   listereo_bench [NAME...]           the named ones (a trailing * matches a prefix); all by default
//   options: --runs N (default 50), --data DIR (default: the package's test/fixtures)
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "bench_registry.h"
#include "listereo/core/package_paths.h"

using listereo::bench::registry;

namespace {

bool matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') return name.rfind(pattern.substr(0, pattern.size() - 1), 0) == 0;
  return pattern == name;
}

int usage(const char* argv0) {
  std::cerr << "usage: " << argv0 << " [--list] [--runs N] [--data DIR] [NAME|PREFIX*]...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::bench::Context ctx;
  std::vector<std::string> patterns;
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--list") {
      list = true;
    } else if (a == "--runs" && i + 1 < argc) {
      ctx.runs = std::atoi(argv[++i]);
      if (ctx.runs < 1) return usage(argv[0]);
    } else if (a == "--data" && i + 1 < argc) {
      ctx.data_dir = argv[++i];
    } else if (a == "-h" || a == "--help") {
      return usage(argv[0]), 0;
    } else if (a.rfind("__", 0) == 0 || a.rfind("--", 0) != 0) {
      if (a.rfind("__", 0) != 0) patterns.push_back(a);  // ignore roslaunch's __name:= etc.
    } else {
      return usage(argv[0]);
    }
  }
  if (ctx.data_dir.empty()) ctx.data_dir = listereo::packageFile("test/fixtures");  // the package's (run-time lookup)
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
