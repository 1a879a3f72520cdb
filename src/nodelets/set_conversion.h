#pragma once
/// @file A synchronized set's messages as the frame processor takes them. Each conversion or check
/// that can fail is a named stage (StageError): bad input never stops the node, the problem is
/// reported (throttled per stage) and the worker waits for the next frame.

#include <functional>
#include <set>
#include <stdexcept>
#include <string>

#include <cv_bridge/cv_bridge.h>

#include "listereo/core/projection.h"
#include "listereo/core/stereo_camera.h"
#include "synced_inputs.h"

namespace listereo::nodelets {

struct StageError : std::runtime_error {
  StageError(const std::string& stage, const std::string& what) : std::runtime_error(what), stage(stage) {}
  std::string stage;  ///< "left image", "camera_info", "image size", "cloud", "frame_id", "sparse depth", ...
};

/// Runs `f`; an exception out of it becomes a StageError of `name`, its message prefixed with it.
template <class F>
auto stage(const char* name, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw StageError(name, std::string(name) + ": " + e.what());
  }
}

struct ConvertedSet {
  /// bgr8, the messages' own bytes where they are bgr8 (cv_bridge::toCvShare): keep the set until the outputs are out.
  cv_bridge::CvImageConstPtr left, right;
  StereoCamera camera;
  PointBuffer points;  ///< the cloud's points (a set with a cloud), its frame_id checked for tf
  cv::Mat sparse;      ///< CV_32FC1 [m], 0 = none (a set with a sparse depth image)
};

class SetConverter {
 public:
  /// @param note gets a camera_info's note on its non-zero distortion (rosio::distortionProblem) once per frame id:
  ///        image_pipeline's rectified topics all have it
  explicit SetConverter(std::function<void(const std::string&)> note) : note_(std::move(note)) {}
  /// @throws StageError
  ConvertedSet convert(const InputSet& in);

 private:
  std::function<void(const std::string&)> note_;
  std::set<std::string> noted_;  // frame ids whose distortion was noted, at most 64
};

}  // namespace listereo::nodelets
