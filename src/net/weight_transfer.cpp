#include "listereo/net/weight_transfer.h"

namespace listereo::net {
namespace {

template <class Dict>
void transfer(const Dict& from, Dict to, const std::string& kind, WeightTransfer& report) {
  for (auto& t : to) {
    const torch::Tensor* source = from.find(t.key());
    if (source && source->sizes() == t.value().sizes()) {
      t.value().copy_(*source);
      report.copied.push_back(kind + " " + t.key());
    } else {
      report.kept.push_back(kind + " " + t.key());
    }
  }
  for (const auto& f : from)
    if (!to.contains(f.key())) report.dropped.push_back(kind + " " + f.key());
}

}  // namespace

WeightTransfer copyMatchingWeights(const LiStereoNet& from, LiStereoNet& to) {
  torch::NoGradGuard no_grad;
  WeightTransfer report;
  transfer(from->named_parameters(), to->named_parameters(), "parameter", report);
  transfer(from->named_buffers(), to->named_buffers(), "buffer", report);
  return report;
}

}  // namespace listereo::net
