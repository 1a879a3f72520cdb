#pragma once
/// @file A classical fill of the LiDAR disparity at full resolution, in LibTorch (no learning): the
/// candidates the fill fusion (fill_fusion.h) chooses between beside the network's own disparity.
/// A pyramid of 2x2 poolings, each level filling the pixels the finer ones left empty:
///  - `mean`: the average disparity of the returns in the pixel's cell (normalised convolution, bilinear
///    between cells), smooth across a surface;
///  - `nearest`: the largest disparity (the closest return) in the cell, which keeps a foreground
///    object's edge where the mean would blend it into the background (IP-Basic's dilation of
///    inverted depth does the same).
/// At a return both are the return itself.

#include <torch/torch.h>

namespace listereo::net {

struct LidarFill {
  torch::Tensor mean;     ///< [B,1,H,W] [px], 0 where no level reached a return
  torch::Tensor nearest;  ///< [B,1,H,W] [px], 0 where no level reached a return
  torch::Tensor level;    ///< [B,1,H,W] pyramid level that filled the pixel (0 = a return; `levels` = none)
  torch::Tensor filled;   ///< [B,1,H,W] 1 where some level reached a return, else 0
};

/// @param lidar_disparity [B,1,H,W] [px] f*B/d at the returns, 0 elsewhere (lidarDisparity, scale 1)
/// @param levels pyramid levels after the full resolution: cells up to 2^levels px wide
LidarFill lidarFill(const torch::Tensor& lidar_disparity, int levels);

}  // namespace listereo::net
