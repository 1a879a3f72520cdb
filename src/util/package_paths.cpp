#include "listereo/util/package_paths.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace listereo::util {
namespace {

// A folder is the package when its package.xml names it (a folder name alone proves nothing:
// catkin's devel space has a share/listereo without package.xml).
bool isPackage(const fs::path& dir) {
  std::ifstream in(dir / "package.xml");
  if (!in) return false;
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return xml.find("<name>listereo</name>") != std::string::npos;
}

std::string fromExecutable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // <prefix>/lib/listereo/<tool> -> <prefix>/share/listereo
  const fs::path share = exe.parent_path().parent_path().parent_path() / "share" / "listereo";
  return isPackage(share) ? share.string() : std::string();
}

std::string fromRosPackagePath() {
  const char* env = std::getenv("ROS_PACKAGE_PATH");
  if (!env) return {};
  std::stringstream entries(env);
  std::string entry;
  while (std::getline(entries, entry, ':')) {
    if (entry.empty()) continue;
    if (isPackage(entry)) return entry;
    std::error_code ec;
    for (fs::directory_iterator it(entry, ec), end; !ec && it != end; it.increment(ec))
      if (it->is_directory(ec) && isPackage(it->path())) return it->path().string();
  }
  return {};
}

}  // namespace

std::string packageDir() {
  if (const char* env = std::getenv("LISTEREO_SHARE_DIR")) {
    if (isPackage(env)) return env;
    throw std::runtime_error(std::string("LISTEREO_SHARE_DIR=") + env + " holds no listereo package.xml");
  }
  if (std::string dir = fromExecutable(); !dir.empty()) return dir;
  if (std::string dir = fromRosPackagePath(); !dir.empty()) return dir;
  const char* rpp = std::getenv("ROS_PACKAGE_PATH");
  throw std::runtime_error(std::string("cannot find the listereo package (its config/ and models/): not installed next to "
                                       "this executable and not on ROS_PACKAGE_PATH (") +
                           (rpp ? rpp : "unset") +
                           "); source the workspace's setup.bash or set LISTEREO_SHARE_DIR");
}

std::string packageFile(const std::string& relative) {
  const std::string dir = packageDir();
  const fs::path file = fs::path(dir) / relative;
  if (!fs::exists(file)) throw std::runtime_error("the listereo package in " + dir + " has no " + relative);
  return file.string();
}

}  // namespace listereo::util
