#include "listereo/data/image_augmentation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "listereo/data/epoch_order.h"
#include "listereo/data/sparsity.h"

namespace listereo::data {
namespace {

// One image's draw of every change.
struct Change {
  double brightness = 0, contrast = 1, gamma = 1, noise = 0, blur = 0;
  double gain[3] = {1, 1, 1};  // B, G, R
};

// A value in [-1, 1) from (seed, tag).
double symmetric(std::uint64_t seed, std::uint64_t tag) { return 2 * pixelHash(mixSeed(seed, tag), 0, 0) - 1; }

Change draw(const ImageAugmentation& o, std::uint64_t seed) {
  Change c;
  c.brightness = o.brightness * symmetric(seed, 1);
  c.contrast = 1 + o.contrast * symmetric(seed, 2);
  c.gamma = 1 + o.gamma * symmetric(seed, 3);
  for (int k = 0; k < 3; ++k) c.gain[k] = 1 + o.colour * symmetric(seed, 4 + k);
  c.noise = o.noise * (symmetric(seed, 7) + 1) / 2;
  c.blur = o.blur * (symmetric(seed, 8) + 1) / 2;
  return c;
}

Change blend(const Change& a, const Change& b, double t) {
  const auto mix = [t](double x, double y) { return (1 - t) * x + t * y; };
  Change c;
  c.brightness = mix(a.brightness, b.brightness);
  c.contrast = mix(a.contrast, b.contrast);
  c.gamma = mix(a.gamma, b.gamma);
  for (int k = 0; k < 3; ++k) c.gain[k] = mix(a.gain[k], b.gain[k]);
  c.noise = mix(a.noise, b.noise);
  c.blur = mix(a.blur, b.blur);
  return c;
}

cv::Mat apply(const cv::Mat& image, const Change& c, std::uint64_t noise_seed) {
  // Gamma, contrast, brightness and gain are one per-channel lookup table on 8-bit values.
  cv::Mat lut(1, 256, CV_8UC3);
  for (int v = 0; v < 256; ++v)
    for (int k = 0; k < 3; ++k) {
      const double x = ((std::pow(v / 255.0, c.gamma) - 0.5) * c.contrast + 0.5 + c.brightness) * c.gain[k];
      lut.at<cv::Vec3b>(0, v)[k] = cv::saturate_cast<uchar>(255.0 * x);
    }
  cv::Mat out;
  cv::LUT(image, lut, out);
  if (c.blur >= 0.3) cv::GaussianBlur(out, out, cv::Size(0, 0), c.blur);
  if (c.noise * 255.0 >= 0.5) {
    cv::Mat noise(out.size(), CV_16SC3);
    cv::RNG rng(noise_seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, c.noise * 255.0);
    cv::Mat sum;
    cv::add(out, noise, sum, cv::noArray(), CV_16SC3);
    sum.convertTo(out, CV_8UC3);  // saturates to [0, 255]
  }
  return out;
}

}  // namespace

void ImageAugmentation::validate() const {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(brightness >= 0 && brightness <= 1, "aug_brightness must be in [0, 1]");
  require(contrast >= 0 && contrast < 1, "aug_contrast must be in [0, 1)");
  require(gamma >= 0 && gamma < 1, "aug_gamma must be in [0, 1)");
  require(colour >= 0 && colour < 1, "aug_colour must be in [0, 1)");
  require(noise >= 0 && noise <= 0.5, "aug_noise must be in [0, 0.5]");
  require(blur >= 0 && blur <= 10, "aug_blur must be in [0, 10] [px]");
  require(stereo_difference >= 0 && stereo_difference <= 1, "aug_stereo_difference must be in [0, 1]");
}

TrainingSample augmentImages(const TrainingSample& sample, const ImageAugmentation& o, std::uint64_t seed) {
  o.validate();
  TrainingSample s = sample;
  if (!o.enabled()) return s;
  const Change left = draw(o, mixSeed(seed, 0x1e));
  const Change right = blend(left, draw(o, mixSeed(seed, 0x21)), o.stereo_difference);
  s.left = apply(sample.left, left, mixSeed(seed, 0x1f));
  s.right = apply(sample.right, right, mixSeed(seed, 0x22));
  return s;
}

}  // namespace listereo::data
