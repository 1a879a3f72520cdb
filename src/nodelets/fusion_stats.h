#pragma once
/// @file A frame's pipeline figures (pipeline::FrameResult) in its FusionStats message.

#include "listereo/FusionStats.h"
#include "listereo/pipeline/frame_processor.h"

namespace listereo::nodelets {

/// The stage times (projection_ms ... mask_ms), the LiDAR points in the image, the sparse density, the share
/// blanked above the scan, the frames dropped and the device; the node's own fields (sync, conversion, tf,
/// messages, totals) are its own.
void setFrameStats(const pipeline::FrameResult& r, std::uint64_t frames_dropped, const std::string& device,
                   FusionStats& stats);

}  // namespace listereo::nodelets
