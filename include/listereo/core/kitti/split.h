#pragma once
/// @file Frame lists of KITTI raw drives: the paper's protocol (its 2,426 test / 1,000
/// validation frames drawn at random from the depth-completion validation set), read from and
/// written to list files (rosio's importer and kitti_to_bag use them).

#include <cstdint>
#include <string>
#include <vector>

namespace listereo {

/// One stereo frame of a raw drive (image_02/image_03 file number `frame`).
struct KittiFrameRef {
  std::string drive;  ///< e.g. 2011_09_26_drive_0002_sync
  int frame = 0;
  bool operator==(const KittiFrameRef& o) const { return drive == o.drive && frame == o.frame; }
  bool operator<(const KittiFrameRef& o) const { return drive < o.drive || (drive == o.drive && frame < o.frame); }
};

/// "2011_09_26" from "2011_09_26_drive_0002_sync". @throws std::invalid_argument otherwise.
std::string kittiDriveDate(const std::string& drive);

/// A list file, one frame per line; blank lines and lines starting with '#' are skipped.
/// Accepted forms (the ones KITTI tools circulate):
///   2011_09_26_drive_0002_sync 0000000005                    (what writeKittiFrameList writes)
///   2011_09_26/2011_09_26_drive_0002_sync 5 l                (monodepth / Eigen-split style)
///   val/2011_09_26_drive_0002_sync/proj_depth/groundtruth/image_02/0000000005.png
///   2011_09_26/2011_09_26_drive_0002_sync/image_02/data/0000000005.png
/// Frames are stereo pairs keyed by the left camera: entries naming image_03 or side "r" are
/// rejected. @throws std::runtime_error naming file:line.
std::vector<KittiFrameRef> readKittiFrameList(const std::string& path);
void writeKittiFrameList(const std::string& path, const std::vector<KittiFrameRef>& frames);

/// The left frames with ground truth under a depth-benchmark folder (e.g.
/// data_depth_annotated/val): <root>/<drive>/proj_depth/groundtruth/image_02/<frame>.png, sorted.
std::vector<KittiFrameRef> listAnnotatedFrames(const std::string& root);

/// Shuffles `frames` with a seeded generator (the same lists on every machine) and cuts them
/// into consecutive parts of the given sizes, each part sorted by drive and frame.
/// @throws std::invalid_argument when the sizes add up to more than frames.size().
std::vector<std::vector<KittiFrameRef>> randomSplit(std::vector<KittiFrameRef> frames,
                                                    const std::vector<std::size_t>& sizes, std::uint64_t seed);

}  // namespace listereo
