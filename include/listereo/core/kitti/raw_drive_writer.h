#pragma once
/// @file Frames streamed into a KITTI raw "sync" drive plus the depth-completion annotations, the
/// layout that openKittiRawDrive / loadKittiRawFrame read (raw_drive.h), frame by frame so that a
/// long drive never has to sit in memory:
///
///     DATE_DIR/calib_cam_to_cam.txt, calib_velo_to_cam.txt
///     DATE_DIR/DRIVE/image_02/data/0000000000.png, image_02/timestamps.txt   (left, RGB PNG)
///     DATE_DIR/DRIVE/image_03/data/..., image_03/timestamps.txt              (right)
///     DATE_DIR/DRIVE/velodyne_points/data/0000000000.bin, timestamps.txt (+ _start, _end)
///     DATE_DIR/DRIVE/proj_depth/velodyne_raw/image_02/0000000000.png         (projected scan)
///     DATE_DIR/DRIVE/proj_depth/groundtruth/image_02/0000000000.png          (depth_gt)
///
/// Depth PNGs are KITTI's uint16 depth * 256; .bin holds x, y, z, intensity float32 (the ring is
/// not part of the format). velodyne_points and proj_depth exist only when frames hold them.

#include <cstdint>
#include <fstream>
#include <string>

#include <Eigen/Core>

#include "listereo/core/frame.h"

namespace listereo {

class KittiRawDriveWriter {
 public:
  /// Creates the image folders and writes the calibration (writeKittiRawCalib).
  /// @throws std::invalid_argument for a drive name that is not one folder name or a rate that is
  ///         not positive, std::runtime_error when a folder or file cannot be written.
  /// @param rate_hz LiDAR revolutions per second: velodyne_points/timestamps_start/_end.txt hold
  ///        stamp -/+ half a revolution (KITTI triggers the cameras as the LiDAR faces forward).
  /// @param left_offset camera 2 from camera 0 in the calibration files (writeKittiRawCalib)
  KittiRawDriveWriter(const std::string& date_dir, const std::string& drive, const StereoLidarRig& rig,
                      double rate_hz = 10.0, const Eigen::Vector3d& left_offset = Eigen::Vector3d::Zero());

  /// Writes frame number framesWritten(); the scan, depth_sparse and depth_gt only where present
  /// (a drive has scans on every frame or on none: openKittiRawDrive rejects a partial one).
  /// @throws std::invalid_argument when an image does not match the rig's size or type, or the
  ///         frame has a scan where frame 0 had none or the other way round,
  ///         std::runtime_error when a file cannot be written.
  void write(const StereoLidarFrame& frame);
  /// Writes the timestamp files (also done by the destructor).
  void close();
  ~KittiRawDriveWriter();

  std::string driveDir() const { return drive_dir_; }
  std::size_t framesWritten() const { return frames_; }

 private:
  StereoLidarRig rig_;
  std::string drive_dir_;
  // The timestamp files' lines (the cameras' and the scans' stamps are the same), written whole by close().
  std::string stamps_, stamps_velo_start_, stamps_velo_end_;
  bool closed_ = false;
  std::int64_t half_sweep_ns_ = 50000000;
  std::size_t frames_ = 0;
  bool scans_ = false;  ///< frame 0 had a scan
};

}  // namespace listereo
