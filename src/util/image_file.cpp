#include "listereo/util/image_file.h"

#include <filesystem>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "listereo/util/atomic_file.h"

namespace listereo::util {

void writeImageFile(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool encoded = false;
  std::string why = "OpenCV cannot encode it";
  try {
    encoded = !image.empty() && cv::imencode(std::filesystem::path(path).extension().string(), image, bytes);
  } catch (const cv::Exception& e) {
    why = e.what();
  }
  if (!encoded)
    throw FileWriteError("cannot write " + path + ": " + (image.empty() ? std::string("the image is empty") : why));
  writeFileAtomically(path, bytes.data(), bytes.size());
}

}  // namespace listereo::util
