#pragma once
/// @file Starting a network from another one's weights when the two configs differ only by added
/// stages (e.g. a fill fusion on a trained model): every parameter and buffer whose name and shape
/// match is copied; the rest keep their initialisation.

#include <string>
#include <vector>

#include "listereo/net/listereo_net.h"

namespace listereo::net {

struct WeightTransfer {
  std::vector<std::string> copied;   ///< names of the tensors taken from the source
  std::vector<std::string> kept;     ///< in the target only (or of another shape): their initialisation stays
  std::vector<std::string> dropped;  ///< in the source only
};

/// Copies `from`'s tensors into `to` by name where the shapes agree.
WeightTransfer copyMatchingWeights(const LiStereoNet& from, LiStereoNet& to);

}  // namespace listereo::net
