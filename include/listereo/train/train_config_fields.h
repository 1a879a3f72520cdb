#pragma once
/// @file The fields of a TrainConfig (core/options.h): its YAML keys, in the order they are written,
/// for tools that list or set them (listereo_train's --help and --KEY VALUE options).

#include "listereo/core/options.h"
#include "listereo/train/train_config.h"

namespace listereo::train {

/// Every key of `config`, referring to its fields (pipeline keys included).
options::Fields trainConfigFields(TrainConfig& config);

}  // namespace listereo::train
