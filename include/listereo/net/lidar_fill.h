#pragma once
/// @file Classical fills of the LiDAR at full resolution (no learning): the candidates the fill fusion
/// (fill_fusion.h) chooses between beside the network's own disparity. They are the two LiDAR-only
/// baselines the network is scored against, run per sample on the CPU (core/nearest_fill.h, core/ip_basic.h):
///  - `nearest`: each pixel takes its nearest return, which keeps every edge where the returns are dense;
///  - `ip_basic`: IP-Basic's morphological fill of inverted depth, smooth across a surface and extended
///    upwards above the top ring.
/// At a return the nearest fill is the return itself; IP-Basic smooths the returns too (its median and bilateral).

#include <torch/torch.h>

namespace listereo::net {

struct LidarFill {
  torch::Tensor nearest;   ///< [B,1,H,W] [px] disparity; 0 where the sample has no return at all
  torch::Tensor ip_basic;  ///< [B,1,H,W] [px] disparity; 0 where IP-Basic filled nothing
  torch::Tensor distance;  ///< [B,1,H,W] [px] from each pixel to its nearest return (inf without returns)
};

/// @param sparse_inverted [B,1,H,W] D_max - d at the returns, 0 elsewhere (as the network's input)
/// @param focal_baseline [B] f*B [px*m];  @param d_max [m];  @param max_disparity the network's ceiling [px]
/// The fills are computed on the CPU and returned on the input's device and in its dtype (float32 inside).
LidarFill lidarFill(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                    double max_disparity);

}  // namespace listereo::net
