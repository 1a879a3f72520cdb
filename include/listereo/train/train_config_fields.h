#pragma once
/// @file The fields of a TrainConfig (util/options.h): its YAML keys, in the order they are written,
/// for tools that list or set them (listereo_train's --help and --KEY VALUE options).

#include "listereo/train/train_config.h"
#include "listereo/util/options.h"

namespace listereo::train {

/// Every key of `config`, referring to its fields (pipeline keys included).
util::options::Fields trainConfigFields(TrainConfig& config);

}  // namespace listereo::train
