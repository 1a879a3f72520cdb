#pragma once
/// @file Horizontal flip of a rectified stereo training sample. Mirroring both images alone would
/// make the right camera the left one of the scene (matches at x + d: a negative disparity), so
/// the images are mirrored *and* swapped: the new left image is the mirrored right one, the new
/// right the mirrored left, and disparity keeps its sign (a match at x - d). The depth maps are
/// moved into the new left camera: each left pixel (u, v) of depth z is at u - f*B/z - doffs in the
/// right image, then mirrored.

#include "listereo/data/training_sample.h"

namespace listereo::data {

/// The flipped sample. Depth maps (sparse, gt, sparse_target, rings) are forward-warped with a
/// z-buffer (nearest wins) to the nearest pixel; pixels no left pixel reaches (the right camera
/// sees behind an edge) are 0. The camera's cx becomes that of the mirrored right image.
TrainingSample flipStereo(const TrainingSample& sample);

}  // namespace listereo::data
