#pragma once
/// @file The node's online adapter (train/online_adapter.h): started from its parameters, and its
/// state in the nodelet's outputs (a frame's FusionStats and /diagnostics).

#include <functional>
#include <memory>
#include <string>

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include "listereo/FusionStats.h"
#include "listereo/net/engine.h"
#include "listereo/train/online_adapter.h"
#include "node_parameters.h"

namespace listereo::nodelets {

/// The adapter of ~online_adaptation, publishing its weights into `engine` (built double-buffered); `info` gets
/// one line on what it does, `warn` its problems. @throws what train::OnlineAdapter throws
std::unique_ptr<train::OnlineAdapter> startOnlineAdaptation(const NodeParameters& p, net::Engine& engine,
                                                            const std::function<void(const std::string&)>& info,
                                                            const std::function<void(const std::string&)>& warn);

/// A published frame as the adapter takes it (its sparse depth the frame's projected scan).
data::TrainingSample adaptationFrame(std::int64_t stamp_ns, const cv::Mat& left, const cv::Mat& right,
                                     const cv::Mat& sparse, const StereoCamera& camera);

/// The adapter's state into a frame's stats (the adaptation_* fields).
void setAdaptationStats(const train::OnlineAdapterState& a, FusionStats& stats);

/// The same state as /diagnostics key-values.
void addAdaptationDiagnostics(const train::OnlineAdapterState& a, diagnostic_updater::DiagnosticStatusWrapper& stat);

}  // namespace listereo::nodelets
