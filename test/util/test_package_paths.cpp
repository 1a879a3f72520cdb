#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "listereo/util/package_paths.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::util;

namespace {

// A package folder: package.xml naming `name`, and config/listereo.yaml.
fs::path makePackage(const fs::path& dir, const std::string& name = "listereo") {
  fs::create_directories(dir / "config");
  std::ofstream(dir / "package.xml") << "<package format=\"3\"><name>" << name << "</name></package>\n";
  std::ofstream(dir / "config" / "listereo.yaml") << "min_range: 2.5\n";
  return dir;
}

class PackagePaths : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / "package_paths";
    fs::remove_all(root_);
    if (const char* p = std::getenv("ROS_PACKAGE_PATH")) saved_rpp_ = p;
    unsetenv("LISTEREO_SHARE_DIR");
  }
  void TearDown() override {
    unsetenv("LISTEREO_SHARE_DIR");
    setenv("ROS_PACKAGE_PATH", saved_rpp_.c_str(), 1);
    fs::remove_all(root_);
  }
  fs::path root_;
  std::string saved_rpp_;
};

}  // namespace

TEST_F(PackagePaths, EnvironmentOverrideWins) {
  const fs::path pkg = makePackage(root_ / "override");
  setenv("LISTEREO_SHARE_DIR", pkg.c_str(), 1);
  EXPECT_EQ(packageDir(), pkg.string());
  EXPECT_EQ(packageFile("config/listereo.yaml"), (pkg / "config" / "listereo.yaml").string());
  try {
    packageFile("models/missing.pt");
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("models/missing.pt"), std::string::npos) << e.what();
  }
  // An override that is no listereo package is an error, not a silent fallback.
  setenv("LISTEREO_SHARE_DIR", makePackage(root_ / "other", "other_pkg").c_str(), 1);
  EXPECT_THROW(packageDir(), std::runtime_error);
}

// As rospack: a package folder named anything, directly in a ROS_PACKAGE_PATH entry (a clone
// under a workspace's src/), found by the name in its package.xml.
TEST_F(PackagePaths, FoundOnRosPackagePath) {
  makePackage(root_ / "ws" / "src" / "some_other", "some_other");
  const fs::path pkg = makePackage(root_ / "ws" / "src" / "listereo_clone");
  setenv("ROS_PACKAGE_PATH", ((root_ / "empty").string() + ":" + (root_ / "ws" / "src").string()).c_str(), 1);
  EXPECT_EQ(packageDir(), pkg.string());
}

TEST_F(PackagePaths, MissingPackageSaysWhatToDo) {
  setenv("ROS_PACKAGE_PATH", (root_ / "nothing").c_str(), 1);
  try {
    packageDir();
    FAIL() << "found a package in an empty ROS_PACKAGE_PATH";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ROS_PACKAGE_PATH"), std::string::npos) << what;
    EXPECT_NE(what.find("LISTEREO_SHARE_DIR"), std::string::npos) << what;
  }
}
