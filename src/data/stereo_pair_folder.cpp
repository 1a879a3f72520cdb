#include "listereo/data/stereo_pair_folder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "listereo/core/kitti/png.h"
#include "listereo/data/row_alignment.h"
#include "listereo/util/options.h"

namespace listereo::data {
namespace {

namespace fs = std::filesystem;

const char* const kHint = " (docs/training.md, \"Real stereo pairs\")";

bool isImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"})
    if (ext == e) return true;
  return false;
}

std::vector<fs::path> imagesIn(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && isImage(e.path())) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The stem with its last "left" (or "right") replaced by `to`: urban1_left -> urban1_right; "" when absent.
std::string swapSide(const std::string& stem, const std::string& from, const std::string& to) {
  const auto at = stem.rfind(from);
  if (at == std::string::npos || at + from.size() != stem.size()) return "";
  return stem.substr(0, at) + to;
}

// LEFT/NAME + RIGHT/NAME: every image on one side needs its partner.
std::vector<StereoPairFiles> subfolderPairs(const fs::path& dir, const std::string& left, const std::string& right) {
  std::vector<StereoPairFiles> pairs;
  for (const fs::path& l : imagesIn(dir / left)) {
    const fs::path r = dir / right / l.filename();
    if (!fs::is_regular_file(r))
      throw std::invalid_argument("stereo pairs " + dir.string() + ": " + r.string() + " is missing (the right image of " +
                                  l.string() + ")");
    pairs.push_back({l.string(), r.string()});
  }
  for (const fs::path& r : imagesIn(dir / right))
    if (!fs::is_regular_file(dir / left / r.filename()))
      throw std::invalid_argument("stereo pairs " + dir.string() + ": " + (dir / left / r.filename()).string() +
                                  " is missing (the left image of " + r.string() + ")");
  return pairs;
}

// [NAME_]left.EXT + [NAME_]right.EXT side by side.
std::vector<StereoPairFiles> suffixPairs(const fs::path& dir) {
  std::vector<StereoPairFiles> pairs;
  const std::vector<fs::path> images = imagesIn(dir);
  const auto partner = [&](const fs::path& p, const std::string& from, const std::string& to) {
    const std::string stem = swapSide(p.stem().string(), from, to);
    return stem.empty() ? fs::path() : dir / (stem + p.extension().string());
  };
  for (const fs::path& p : images) {
    const fs::path r = partner(p, "left", "right");
    if (!r.empty() && !fs::is_regular_file(r))
      throw std::invalid_argument("stereo pairs " + dir.string() + ": " + r.string() + " is missing (the right image of " +
                                  p.string() + ")");
    if (!r.empty()) pairs.push_back({p.string(), r.string()});
    const fs::path l = partner(p, "right", "left");
    if (!l.empty() && !fs::is_regular_file(l))
      throw std::invalid_argument("stereo pairs " + dir.string() + ": " + l.string() + " is missing (the left image of " +
                                  p.string() + ")");
  }
  return pairs;
}

StereoPairCalibration readCalibration(const std::string& file, StereoPairFolder& f, std::string& images) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("stereo pairs: cannot read the calibration " + file + kHint);
  std::stringstream text;
  text << in.rdbuf();
  StereoPairCalibration c;
  util::options::Fields fields;
  fields.add("fx", c.fx).add("fy", c.fy).add("cx", c.cx).add("cy", c.cy).add("doffs", c.doffs);
  fields.add("baseline", c.baseline).add("rectified", c.rectified).add("pairs", images);
  fields.add("left_folder", f.left_folder).add("right_folder", f.right_folder);
  util::options::readYaml(text.str(), fields, "stereo pair calibration " + file);
  const auto require = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("stereo pair calibration " + file + ": " + what + kHint);
  };
  require(c.fx > 0 && std::isfinite(c.fx), "fx [px] must be given and > 0");
  require(c.baseline > 0 && std::isfinite(c.baseline), "baseline [m] must be given and > 0");
  require(c.fy >= 0 && std::isfinite(c.fy) && std::isfinite(c.cx) && std::isfinite(c.cy) && std::isfinite(c.doffs),
          "fy, cx, cy and doffs must be finite (fy >= 0)");
  require(c.rectified,
          "the pairs must be rectified (rows aligned, one focal length): rectify them first (stereo_image_proc, "
          "cv::stereoRectify) and say so with 'rectified: true'");
  return c;
}

std::string describe(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

StereoPairFolder openStereoPairFolder(const std::string& entry) {
  StereoPairFolder f;
  const fs::path path(entry);
  if (fs::is_directory(path)) {
    f.calibration_file = (path / kStereoPairCalibration).string();
    if (!fs::is_regular_file(f.calibration_file))
      throw std::invalid_argument("stereo pairs " + entry + ": no calibration (" + f.calibration_file +
                                  " is missing; it gives fx [px], baseline [m] and rectified: true)" + kHint);
  } else if (fs::is_regular_file(path)) {
    f.calibration_file = entry;
  } else {
    throw std::invalid_argument("stereo pairs " + entry + " do not exist (a folder of pairs or its calibration YAML)");
  }
  std::string images;
  f.calibration = readCalibration(f.calibration_file, f, images);
  const fs::path base = fs::path(f.calibration_file).parent_path();
  f.images = images.empty() ? base.string() : fs::path(images).is_absolute() ? images : (base / images).lexically_normal().string();
  if (!fs::is_directory(f.images))
    throw std::invalid_argument("stereo pair calibration " + f.calibration_file + ": the folder of pairs " + f.images +
                                " does not exist");
  const bool subfolders =
      fs::is_directory(fs::path(f.images) / f.left_folder) || fs::is_directory(fs::path(f.images) / f.right_folder);
  f.pairs = subfolders ? subfolderPairs(f.images, f.left_folder, f.right_folder) : suffixPairs(f.images);
  if (f.pairs.empty())
    throw std::invalid_argument("stereo pairs " + f.images + ": no pairs (expected " + f.left_folder + "/NAME + " +
                                f.right_folder + "/NAME, or [NAME_]left.EXT + [NAME_]right.EXT)" + kHint);
  return f;
}

TrainingSample readStereoPair(const StereoPairFolder& folder, std::size_t i, bool check_rows) {
  const StereoPairFiles& files = folder.pairs.at(i);
  TrainingSample s;
  try {
    s.left = readColorPng(files.left);
    s.right = readColorPng(files.right);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("stereo pair: ") + e.what());
  }
  const std::string which = files.left + " / " + files.right;
  if (s.left.size() != s.right.size())
    throw std::invalid_argument("stereo pair " + which + ": the images differ in size (" + describe(s.left.size()) +
                                " and " + describe(s.right.size()) + ")");
  const StereoPairCalibration& c = folder.calibration;
  ProjectionMatrix P_left = ProjectionMatrix::Zero();
  const double fy = c.fy > 0 ? c.fy : c.fx;
  const double cx = c.cx >= 0 ? c.cx : s.left.cols / 2.0, cy = c.cy >= 0 ? c.cy : s.left.rows / 2.0;
  P_left << c.fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0;
  ProjectionMatrix P_right = P_left;
  P_right(0, 2) = cx - c.doffs;
  P_right(0, 3) = -c.fx * c.baseline;  // P(0,3) = -fx B, as a ROS camera_info
  try {
    s.camera = StereoCamera::fromProjections(P_left, P_right, s.left.size(), s.right.size());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("stereo pair " + which + " with " + folder.calibration_file + ": " + e.what());
  }
  if (check_rows) {
    const RowAlignment rows = measureRowAlignment(s.left, s.right);
    if (rows.matches >= 8 && std::abs(rows.vertical_offset) > kMaxRowOffset)
      throw std::invalid_argument("stereo pair " + which + " is not rectified: matched patches lie " +
                                  std::to_string(rows.vertical_offset) + " px apart vertically (median of " +
                                  std::to_string(rows.matches) + "; at most 1 px accepted)");
  }
  s.stamp_ns = static_cast<std::int64_t>(i);
  s.sparse = cv::Mat::zeros(s.left.size(), CV_32FC1);  // no return: the input of a frame without LiDAR
  return s;
}

}  // namespace listereo::data
