// listereo_sim: renders a synthetic KITTI-like drive (listereo::sim::Generator) into a rosbag with
// the kitti2bag layout and/or a KITTI raw-drive folder. Progress on stderr; Ctrl-C stops cleanly
// (the partial bag is removed by its writer).
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "listereo/core/kitti/raw_drive_writer.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/sim/generator.h"
#include "listereo/sim/sim_command_line.h"
#include "listereo/util/write_signals.h"

using namespace listereo;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void onSignal(int) { g_interrupted = 1; }

rosio::BagCompression compression(const std::string& name) {
  if (name == "lz4") return rosio::BagCompression::kLz4;
  if (name == "bz2") return rosio::BagCompression::kBz2;
  return rosio::BagCompression::kNone;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  sim::SimCommandLine cl;
  try {
    cl = sim::parseSimCommandLine(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const std::exception& e) {
    std::cerr << "listereo_sim: " << e.what() << "\n" << sim::simUsage();
    return 2;
  }
  if (cl.help) {
    std::cout << sim::simUsage();
    return 0;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    const sim::Generator generator(cl.config);
    const sim::StreetScene& s = generator.scene();
    std::cerr << "listereo_sim: seed " << cl.config.seed << ", " << cl.config.frames << " frames, "
              << cl.config.camera.size.width << "x" << cl.config.camera.size.height << ", " << cl.config.lidar.name
              << "; street of " << static_cast<int>(s.x_end - s.x_begin) << " m: " << s.buildings << " buildings, "
              << s.parked_cars << " parked and " << s.moving_cars << " moving cars, " << s.trees << " trees ("
              << s.primitives.size() << " primitives)\n";
    std::unique_ptr<rosio::BagWriter> bag;
    std::unique_ptr<KittiRawDriveWriter> folder;
    if (!cl.bag_path.empty()) {
      const std::filesystem::path parent = std::filesystem::path(cl.bag_path).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
      bag = std::make_unique<rosio::BagWriter>(cl.bag_path, generator.rig(), compression(cl.compression));
    }
    if (!cl.kitti_dir.empty())
      folder = std::make_unique<KittiRawDriveWriter>(cl.kitti_dir, sim::kittiDriveName(cl.config), generator.rig(),
                                                     cl.config.rate_hz, sim::kittiLikeLeftOffset(cl.config.camera));
    const bool tty = isatty(STDERR_FILENO);
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < generator.frameCount(); ++i) {
      if (g_interrupted) throw std::runtime_error("interrupted");
      const sim::SimFrame f = generator.frame(i);
      if (bag) bag->write(f.frame);
      if (folder) folder->write(f.frame);
      const int done = i + 1;
      if (tty || done % 10 == 0 || done == generator.frameCount()) {
        const double s_elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cerr << (tty ? "\r" : "") << "listereo_sim: frame " << done << "/" << generator.frameCount() << " ("
                  << done / s_elapsed << " frames/s)" << (tty && done < generator.frameCount() ? "" : "\n")
                  << std::flush;
      }
    }
    if (bag) {
      bag->close();
      std::cerr << "listereo_sim: wrote " << cl.bag_path << "\n";
    }
    if (folder) {
      folder->close();
      std::cerr << "listereo_sim: wrote " << folder->driveDir() << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "\nlistereo_sim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
