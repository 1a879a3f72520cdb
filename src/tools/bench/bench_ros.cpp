// Bags of the real KITTI frames: writing one frame, reading frames back through the
// synchronizer, and importing the bundled 7-frame raw drive (PNG decoding included).
#include <algorithm>
#include <filesystem>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>

#include "bench_registry.h"
#include "listereo/core/kitti/object.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/kitti_import.h"

namespace listereo::bench {
namespace {

namespace fs = std::filesystem;

/// A scratch folder for the bags, removed afterwards.
struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("listereo_bench_ros_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

KittiObjectFrame objectFrame(const Context& ctx) {
  return loadKittiObjectFrame(listKittiObjectFrames(ctx.data_dir + "/kitti_object").front(), rosio::kObjectStamp0);
}

Result writeFrame(const Context& ctx) {
  const Scratch scratch;
  KittiObjectFrame o = objectFrame(ctx);
  rosio::BagWriter writer((scratch.dir / "write.bag").string(), o.rig);
  Result r;
  r.name = "bag_write_kitti_object_frame";
  r.times_ms = timeRuns(ctx.runs, [&] {
    o.frame.stamp_ns += rosio::kObjectPeriod;
    writer.write(o.frame);
  });
  writer.close();
  r.add("bytes_per_frame", static_cast<double>(fs::file_size(scratch.dir / "write.bag")) / writer.framesWritten());
  r.add("points", static_cast<double>(o.frame.scan.size()));
  return r;
}

Result readFrames(const Context& ctx) {
  constexpr int kFrames = 10;
  const Scratch scratch;
  const std::string bag = (scratch.dir / "read.bag").string();
  KittiObjectFrame o = objectFrame(ctx);
  {
    rosio::BagWriter writer(bag, o.rig);
    for (int k = 0; k < kFrames; ++k, o.frame.stamp_ns += rosio::kObjectPeriod) writer.write(o.frame);
    writer.close();
  }
  const rosio::BagFrameReader reader;
  std::size_t frames = 0;
  Result r;
  r.name = "bag_read_kitti_object_10_frames";
  r.times_ms = timeRuns(std::max(1, ctx.runs / 5), [&] {
    reader.read(bag, [&](const StereoLidarFrame&, const StereoLidarRig&) { ++frames; });
  }, 1);
  r.add("frames_per_run", kFrames);
  r.add("median_ms_per_frame", percentile(r.times_ms, 0.5) / kFrames);
  return r;
}

Result importDrive(const Context& ctx) {
  const Scratch scratch;
  const KittiRawDrive drive = openKittiRawDrive(ctx.data_dir + "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync");
  Result r;
  r.name = "kitti_import_drive_0023_7_frames";
  r.times_ms = timeRuns(std::max(1, ctx.runs / 5), [&] {
    rosio::importKittiRawDrive(drive, (scratch.dir / "0023.bag").string());
  }, 1);
  r.add("frames_per_run", static_cast<double>(drive.frames.size()));
  r.add("median_ms_per_frame", percentile(r.times_ms, 0.5) / drive.frames.size());
  return r;
}

const Registrar kWrite{"bag_write_kitti_object_frame",
                       "BagWriter::write of the real object frame (2 x 1242x375 bgr8, 103,344-point cloud)",
                       writeFrame};
const Registrar kRead{"bag_read_kitti_object_10_frames",
                      "BagFrameReader over a 10-frame bag of the object frame (sync, conversions, tf)", readFrames};
const Registrar kImport{"kitti_import_drive_0023_7_frames",
                        "kitti_to_bag raw on the bundled drive 0023 (PNG decoding, 7 frames, no scans)", importDrive};

}  // namespace
}  // namespace listereo::bench
