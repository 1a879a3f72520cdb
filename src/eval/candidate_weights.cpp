#include "listereo/eval/candidate_weights.h"

#include <stdexcept>

namespace listereo::eval {

void CandidateWeightMeans::add(const CandidateWeights& weights, const cv::Mat& pixels) {
  if (weights.maps.empty() || cv::countNonZero(pixels) == 0) return;
  if (weights.names.size() != weights.maps.size())
    throw std::invalid_argument("CandidateWeightMeans: " + std::to_string(weights.names.size()) + " names for " +
                                std::to_string(weights.maps.size()) + " weight maps");
  if (images_ == 0) {
    names_ = weights.names;
    sum_.assign(names_.size(), 0.0);
  } else if (weights.names != names_) {
    throw std::invalid_argument("CandidateWeightMeans: the candidates changed between images");
  }
  for (std::size_t k = 0; k < weights.maps.size(); ++k) sum_[k] += cv::mean(weights.maps[k], pixels)[0];
  ++images_;
}

std::vector<double> CandidateWeightMeans::mean() const {
  std::vector<double> m = sum_;
  for (double& v : m) v /= static_cast<double>(images_);
  return m;
}

}  // namespace listereo::eval
