#pragma once
/// @file Writing an image file the way every other file is written (util/atomic_file.h): encoded in
/// memory by OpenCV, then through an AtomicFile, so that a planted link is not followed and a failed
/// write leaves the previous file.

#include <string>

#include <opencv2/core.hpp>

namespace listereo::util {

/// Encodes `image` in the format of `path`'s extension (.png, .jpg, ...) and writes it atomically.
/// @throws FileWriteError naming `path` (an unknown extension, an image the format cannot hold, a failed write)
void writeImageFile(const std::string& path, const cv::Mat& image);

}  // namespace listereo::util
