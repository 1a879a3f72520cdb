// kitti_to_bag: KITTI raw drives, depth-completion annotations and object frames to bags with
// the kitti2bag layout (listereo::rosio::importKitti*), plus the paper's random split of the
// depth-completion validation set into frame lists.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "listereo/rosio/kitti_import.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

namespace fs = std::filesystem;
using namespace listereo;
using namespace listereo::rosio;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void onSignal(int) { g_interrupted = 1; }

struct Args {
  std::string command, input, out, calib_dir, raw_root, out_dir, frames, ids, compression = "none";
  std::vector<std::string> depth_roots, lists;
  std::string sizes = "2426,1000", names = "test,val";
  std::string seed = "0";
  std::vector<std::string> positional;  // COMMAND [DIR]
};

util::CommandLine commandLine(Args& a) {
  util::CommandLine cl("kitti_to_bag", "raw|object|split|make-split [DIR] [options]",
                       "KITTI raw drives, depth-completion annotations and object frames to bags with the kitti2bag layout.");
  cl.positional("COMMAND [DIR]", a.positional, "raw DRIVE_DIR, object DIR, split or make-split (below)");
  cl.option("--out", a.out, "OUT.bag", "the bag to write (raw, object)").alias("-o", false);
  cl.option("--calib-dir", a.calib_dir, "DIR", "raw: calibration folder (default: the drive's parent folder)");
  cl.repeated("--depth-root", a.depth_roots, "DIR",
              "data_depth_velodyne / data_depth_annotated root: <root>[/train|/val]/<drive>/proj_depth");
  cl.option("--frames", a.frames, "A-B|A,B,...", "raw: the file numbers to convert (default: all)");
  cl.option("--ids", a.ids, "ID,ID,...", "object: the frames to convert (default: all)");
  cl.option("--raw-root", a.raw_root, "ROOT", "split: drives in ROOT/<date>/<drive>");
  cl.repeated("--list", a.lists, "LIST.txt", "split: a frame list");
  cl.option("--out-dir", a.out_dir, "DIR", "split, make-split: the output folder");
  cl.option("--sizes", a.sizes, "N,N,...", "make-split: frames per list");
  cl.option("--names", a.names, "NAME,NAME,...", "make-split: the lists' names");
  cl.option("--seed", a.seed, "S", "make-split: shuffle seed");
  cl.option("--compression", a.compression, "none|lz4|bz2", "bag chunk compression");
  cl.epilog(
      "commands:\n"
      "  kitti_to_bag raw DRIVE_DIR -o OUT.bag [--calib-dir DIR] [--depth-root DIR]... [--frames A-B|A,B,...]\n"
      "      a raw sync drive (<date>/<date>_drive_<nnnn>_sync); calibration from its parent folder;\n"
      "      proj_depth/velodyne_raw and groundtruth from the drive or from a --depth-root\n"
      "      (data_depth_velodyne, data_depth_annotated: <root>[/train|/val]/<drive>/proj_depth)\n"
      "  kitti_to_bag object DIR -o OUT.bag [--ids ID,ID,...]\n"
      "      object format: DIR/image_2, image_3, velodyne, calib; or one frame: calib.txt, left.png,\n"
      "      right.png, lidar.bin\n"
      "  kitti_to_bag split --raw-root ROOT --list LIST.txt [--list ...] --out-dir DIR [--depth-root DIR]...\n"
      "      each list becomes DIR/<list name>/<drive>.bag (drives in ROOT/<date>/<drive>)\n"
      "  kitti_to_bag make-split --depth-root VAL_DIR --out-dir DIR [--sizes 2426,1000] [--names test,val] [--seed 0]\n"
      "      the paper's protocol: frames with ground truth in VAL_DIR (data_depth_annotated/val)\n"
      "      shuffled with the seed and cut into DIR/<name>.txt lists");
  return cl;
}

// What each command needs, checked before anything is read.
void checkUsage(Args& a) {
  if (a.positional.empty() || a.positional.size() > 2) throw util::UsageError("give a command: raw, object, split or make-split");
  a.command = a.positional[0];
  if (a.positional.size() == 2) a.input = a.positional[1];
  if (a.command == "raw" || a.command == "object") {
    if (a.input.empty() || a.out.empty()) throw util::UsageError(a.command + " needs DIR and -o OUT.bag");
  } else if (a.command == "split") {
    if (a.raw_root.empty() || a.lists.empty() || a.out_dir.empty()) throw util::UsageError("split needs --raw-root, --list and --out-dir");
  } else if (a.command == "make-split") {
    if (a.depth_roots.size() != 1 || a.out_dir.empty()) throw util::UsageError("make-split needs one --depth-root and --out-dir");
  } else {
    throw util::UsageError("unknown command '" + a.command + "' (raw, object, split or make-split)");
  }
}

/// A non-negative integer option value, or an error that names the option.
unsigned long long toNumber(const std::string& text, const std::string& option) {
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || text[0] == '-')
    throw std::invalid_argument(option + ": \"" + text + "\" is not a non-negative integer");
  return v;
}

/// "5-100" or "5,6,9" -> file numbers of `drive`: each is checked against its last frame before a range is
/// expanded (a number past 2^31 wrapped to frame 0; a range to 2^31 - 1 did not fit in memory).
std::vector<int> parseFrames(const std::string& s, const KittiRawDrive& drive) {
  const int last = drive.frames.empty() ? -1 : drive.frames.back();
  const auto frame = [&](const std::string& text) {
    const unsigned long long v = toNumber(text, "--frames");
    if (last < 0 || v > static_cast<unsigned long long>(last))
      throw std::invalid_argument("--frames: " + text + " is past the last frame of " + drive.dir + " (" +
                                  std::to_string(last) + "; its image_02/data holds " +
                                  std::to_string(drive.frames.size()) + " frames)");
    return static_cast<int>(v);
  };
  std::vector<int> out;
  for (const std::string& tok : util::splitList(s)) {
    const auto dash = tok.find('-');
    if (dash == std::string::npos) {
      out.push_back(frame(tok));
    } else {
      const int a = frame(tok.substr(0, dash));
      const int b = frame(tok.substr(dash + 1));
      if (b < a) throw std::invalid_argument("--frames: range \"" + tok + "\" ends before it starts");
      for (int i = a; i <= b; ++i) out.push_back(i);
    }
  }
  return out;
}

BagCompression parseCompression(const std::string& s) {
  static const std::map<std::string, BagCompression> m = {
      {"none", BagCompression::kNone}, {"lz4", BagCompression::kLz4}, {"bz2", BagCompression::kBz2}};
  const auto it = m.find(s);
  if (it == m.end()) throw std::invalid_argument("--compression must be none, lz4 or bz2, got \"" + s + "\"");
  return it->second;
}

/// Progress on stderr at most every 2 s per bag and at its last frame; Ctrl-C stops the import
/// (the unfinished bag is removed by the writer).
ProgressCallback progressPrinter() {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  auto start = std::make_shared<std::chrono::steady_clock::time_point>();
  return [last, start](const ImportProgress& p) {
    if (g_interrupted) throw std::runtime_error("interrupted; " + p.bag + " was not written");
    const auto now = std::chrono::steady_clock::now();
    if (p.done == 1) *start = now;
    if (p.done != p.total && now - *last < std::chrono::seconds(2)) return;
    *last = now;
    const double s = std::chrono::duration<double>(now - *start).count();
    std::cerr << "kitti_to_bag: " << p.bag << ": " << p.done << "/" << p.total << " frames ("
              << 100 * p.done / p.total << "%)";
    if (p.done > 1 && s > 0) std::cerr << ", " << static_cast<int>((p.done - 1) / s * 10) / 10.0 << " frames/s";
    std::cerr << "\n";
  };
}

void printReport(const ImportReport& r) {
  std::cout << "wrote " << r.bag << ": " << r.frames << " frames (" << r.with_scan << " with a scan, "
            << r.with_sparse_depth << " with sparse depth, " << r.with_ground_truth << " with ground truth)\n";
  if (!r.empty_scans.empty()) {
    std::cerr << "kitti_to_bag: warning: " << r.empty_scans.size() << " of " << r.frames << " frames in " << r.bag
              << " have an empty scan (0 points, a 0-byte .bin): their clouds are empty, the node gets no LiDAR there:";
    for (std::size_t i = 0; i < r.empty_scans.size() && i < 5; ++i) std::cerr << " " << r.empty_scans[i];
    std::cerr << (r.empty_scans.size() > 5 ? " ...\n" : "\n");
  }
}

int run(const Args& a) {
  KittiImportOptions options;
  options.compression = parseCompression(a.compression);
  options.progress = progressPrinter();
  KittiRawOptions raw;
  raw.calib_dir = a.calib_dir;
  raw.depth_roots = a.depth_roots;
  if (a.command == "raw") {
    const KittiRawDrive drive = openKittiRawDrive(a.input, raw);
    printReport(importKittiRawDrive(drive, a.out, a.frames.empty() ? std::vector<int>{} : parseFrames(a.frames, drive), options));
  } else if (a.command == "object") {
    printReport(importKittiObjectFrames(listKittiObjectFrames(a.input, util::splitList(a.ids)), a.out, options));
  } else if (a.command == "split") {
    for (const ImportReport& r : importKittiSplits(a.raw_root, a.lists, a.out_dir, raw, options)) printReport(r);
  } else if (a.command == "make-split") {
    std::vector<std::size_t> sizes;
    for (const std::string& s : util::splitList(a.sizes)) sizes.push_back(toNumber(s, "--sizes"));
    const std::vector<std::string> names = util::splitList(a.names);
    if (names.size() != sizes.size()) throw std::invalid_argument("--names and --sizes differ in length");
    std::vector<std::string> paths;  // checked before anything is read or written
    for (const std::string& name : names) paths.push_back(util::fileInFolder(a.out_dir, name, "--names: list name") + ".txt");
    const std::vector<KittiFrameRef> all = listAnnotatedFrames(a.depth_roots.front());
    const auto parts = randomSplit(all, sizes, toNumber(a.seed, "--seed"));
    fs::create_directories(a.out_dir);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const std::string& path = paths[i];
      writeKittiFrameList(path, parts[i]);
      std::cout << "wrote " << path << ": " << parts[i].size() << " of " << all.size() << " frames (seed " << a.seed
                << ")\n";
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  Args a;
  util::CommandLine cl = commandLine(a);
  if (const auto exit_code = cl.parseOrExit(argc, argv, [&] { checkUsage(a); })) return *exit_code;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::cerr << "kitti_to_bag: " << e.what() << "\n";
    return 1;
  }
}
