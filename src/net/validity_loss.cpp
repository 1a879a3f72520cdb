#include "listereo/net/validity_loss.h"

#include "listereo/core/depth_tolerance.h"

namespace listereo::net {

ValidityTarget validityTarget(const torch::Tensor& depth, const torch::Tensor& target, const torch::Tensor& no_surface,
                              double sky_weight) {
  torch::NoGradGuard no_grad;
  const torch::Tensor d = depth.detach().to(torch::kFloat32), t = target.to(torch::kFloat32);
  const torch::Tensor surface = (t > 0) & torch::isfinite(t);
  const torch::Tensor tolerance = (t * kToleranceFraction).clamp_min(kToleranceFloor);  // [m]
  const torch::Tensor right = surface & torch::isfinite(d) & ((d - t).abs() < tolerance);
  const torch::Tensor sky = no_surface.defined() ? (no_surface != 0) & ~surface : torch::zeros_like(surface);
  ValidityTarget out;
  out.label = right.to(torch::kFloat32);
  out.weight = surface.to(torch::kFloat32) + sky.to(torch::kFloat32) * sky_weight;
  return out;
}

torch::Tensor validityLoss(const torch::Tensor& logit, const ValidityTarget& target) {
  const torch::Tensor z = logit.to(torch::kFloat32);
  const torch::Tensor total = target.weight.sum();
  // Numerically stable: max(z, 0) - z*y + log(1 + exp(-|z|)).
  const torch::Tensor bce = z.clamp_min(0) - z * target.label + torch::log1p(torch::exp(-z.abs()));
  return (bce * target.weight).sum() / total.clamp_min(1e-12);
}

}  // namespace listereo::net
