#pragma once
/// @file What the Engine does not return: the network's depth before its fill fusion stage and the weights
/// that stage gives each candidate (net/fill_fusion.h), for one frame.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"
#include "listereo/net/engine.h"

namespace listereo::eval {

/// The fill fusion's candidates, in the order of its weight channels (net::FillFusionOutput::weights).
const std::vector<std::string>& fillFusionCandidates();

struct NetworkStages {
  cv::Mat depth_network;              ///< CV_32FC1 [m]: before the fill fusion; the final depth without the stage
  std::vector<cv::Mat> fill_weights;  ///< CV_32FC1 per candidate (fillFusionCandidates()); empty without the stage
};

/// Runs the Engine's network once on a frame, preprocessed as Engine::infer does (device, precision, layout).
/// @param sparse CV_32FC1 [m] of the images' size, 0 = none
NetworkStages runNetworkStages(net::Engine& engine, const cv::Mat& left, const cv::Mat& right, const cv::Mat& sparse,
                               const StereoCamera& camera);

}  // namespace listereo::eval
