#pragma once
/// @file Conversions between ROS messages and the ROS-free core types: CameraInfo <-> StereoCamera,
/// sensor_msgs/Image <-> cv::Mat, PointCloud2 <-> PointBuffer / LidarScan, tf <-> Eigen.
/// Every function that reads a message checks it and throws std::invalid_argument naming the
/// message field and the problem; none of them crashes on a malformed message.

#include <cstdint>
#include <string>

#include <Eigen/Geometry>
#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/TransformStamped.h>
#include <opencv2/core.hpp>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include "listereo/core/frame.h"
#include "listereo/core/projection.h"
#include "listereo/core/stereo_camera.h"

namespace listereo::rosio {

// ---- camera_info -------------------------------------------------------------------------

/// CameraInfo::P (row-major 3x4) as a matrix.
ProjectionMatrix projectionFromCameraInfo(const sensor_msgs::CameraInfo& info);

/// The rectified pair from the two camera_info messages (P and width/height, as
/// stereo_image_proc uses them; K, R, D describe the unrectified cameras and are ignored).
/// @throws std::invalid_argument when a size is below StereoCamera::kMinImageSide, a focal length is
/// not plausible, or the pair is not rectified.
StereoCamera stereoCameraFromInfos(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right);

/// Empty, or a note that `info` has a non-zero D: normal for image_pipeline's rectified topics (they
/// keep the raw camera's camera_info), wrong if the images are raw; said once, not per frame.
std::string distortionProblem(const sensor_msgs::CameraInfo& info);

/// camera_info of one camera of a rectified pair in the ROS convention: K from fx, fy, cx, cy
/// (right cx = cx - doffs), R = I, D = 5 zeros (plumb_bob), P = K [I | t] with t = 0 for the
/// left camera and P(0,3) = -fx*B for the right one; width/height from camera.size.
sensor_msgs::CameraInfo cameraInfoFromStereo(const StereoCamera& camera, bool right_camera,
                                             const std_msgs::Header& header);

// ---- images ------------------------------------------------------------------------------

/// A colour image as CV_8UC3 BGR through cv_bridge, sharing `msg`: for bgr8 the message's own bytes
/// (cv_bridge::toCvShare, no copy; the result keeps `msg` alive and must not be written), for the other
/// colour encodings a conversion: rgb8, bgra8, rgba8, mono8 (grey in three channels), yuv422, the four
/// bayer patterns (debayered) and the 16-bit bgr16, rgb16, bgra16, rgba16, mono16, bayer_*16 (scaled
/// by 255/65535). @throws std::invalid_argument naming the encoding for a non-colour one (32FC1, 8UC3,
/// 16UC1, ...), or for a message whose step/data do not match its size (checked before cv_bridge reads it).
cv_bridge::CvImageConstPtr colorImageShare(const sensor_msgs::ImageConstPtr& msg);

/// The same as a copy that does not refer to `msg` (bag readers, tools).
cv::Mat colorImageFromMsg(const sensor_msgs::Image& msg);

/// A depth image [m] as CV_32FC1 (a copy) in the core convention: 32FC1 in metres or 16UC1 in
/// millimetres (REP 118, depth_image_proc's two encodings) in the host's byte order; NaN, Inf and
/// values <= 0 ("no measurement") become 0. @throws std::invalid_argument naming any other encoding.
cv::Mat depthImageFromMsg(const sensor_msgs::Image& msg);

/// CV_8UC3 BGR -> bgr8. @throws std::invalid_argument for another Mat type.
sensor_msgs::Image colorImageToMsg(const cv::Mat& bgr, const std_msgs::Header& header);

/// CV_32FC1 [m], 0 = none -> 32FC1 with NaN where there is no measurement (REP 118).
sensor_msgs::Image depthImageToMsg(const cv::Mat& depth, const std_msgs::Header& header);

// ---- point clouds ------------------------------------------------------------------------

/// A view of the cloud's points without copying (the message must outlive the view).
/// x, y, z must be float32 fields; intensity is the float32 field "intensity" (or kitti2bag's
/// "i") when present, otherwise intensity_offset = -1.
/// @throws std::invalid_argument when x/y/z are missing or not float32, the cloud is
///         big-endian, rows are padded, or data is shorter than width*height*point_step.
PointBuffer pointBufferFromCloud(const sensor_msgs::PointCloud2& cloud);

/// A copy of the cloud as a LidarScan: x, y, z, intensity (0 without an intensity field) and
/// ring when the cloud has a uint16 "ring" field (as the velodyne driver publishes it).
LidarScan lidarScanFromCloud(const sensor_msgs::PointCloud2& cloud);

/// LidarScan -> PointCloud2 (height 1): float32 x, y, z, intensity at offsets 0, 4, 8, 12 and,
/// when the scan has rings, uint16 ring at 16 (point_step 20, else 16).
/// @throws std::invalid_argument when scan.ring is neither empty nor one per point.
sensor_msgs::PointCloud2 cloudFromLidarScan(const LidarScan& scan, const std_msgs::Header& header);

// ---- time and tf ---------------------------------------------------------------------------

/// [ns since the epoch] <-> ros::Time, exact. @throws std::invalid_argument for negative or
/// out-of-range stamps.
ros::Time rosTimeFromNs(std::int64_t stamp_ns);
std::int64_t nsFromRosTime(const ros::Time& t);

/// T (p_parent = T * p_child) as a TransformStamped from `parent` to `child`. The rotation is
/// the nearest orthonormal one (calibration files print rotations with ~7 digits).
geometry_msgs::TransformStamped transformMsg(const Eigen::Isometry3d& T_parent_child, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp);

}  // namespace listereo::rosio
