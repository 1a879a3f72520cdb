#include "set_conversion.h"

#include "listereo/pipeline/input_checks.h"
#include "listereo/rosio/conversions.h"

namespace listereo::nodelets {
namespace {

void check(const char* name, const std::string& problem) {
  if (!problem.empty()) throw StageError(name, std::string(name) + ": " + problem);
}

}  // namespace

ConvertedSet SetConverter::convert(const InputSet& in) {
  ConvertedSet s;
  s.left = stage("left image", [&] { return rosio::colorImageShare(in.left); });
  s.right = stage("right image", [&] { return rosio::colorImageShare(in.right); });
  s.camera = stage("camera_info", [&] { return rosio::stereoCameraFromInfos(*in.left_info, *in.right_info); });
  for (const auto* info : {in.left_info.get(), in.right_info.get()}) {
    const std::string note = rosio::distortionProblem(*info);
    if (!note.empty() && noted_.size() < 64 && noted_.insert(info->header.frame_id).second) note_(note);
  }
  check("image size", pipeline::imageSizeProblem(s.left->image.size(), s.right->image.size(), s.camera.size));
  if (in.cloud) {
    s.points = stage("cloud", [&] { return rosio::pointBufferFromCloud(*in.cloud); });
    // Before any tf lookup: tf2 would print an error on every poll of a lookup with a bad id.
    check("frame_id", pipeline::frameIdProblem("cloud", in.cloud->header.frame_id));
    check("frame_id", pipeline::frameIdProblem("left image", in.left->header.frame_id));
  } else {
    s.sparse = stage("sparse depth", [&] { return rosio::depthImageFromMsg(*in.sparse); });
  }
  return s;
}

}  // namespace listereo::nodelets
