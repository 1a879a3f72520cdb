#pragma once
/// @file The node's private parameters as ParamValues (node_parameters.h): the thin ROS side.

#include <ros/node_handle.h>

#include "node_parameters.h"

namespace listereo::nodelets {

/// Every parameter under `pnh`'s namespace, by its name relative to it ("queue_size",
/// "compressed/format").
ParamValues privateParameters(const ::ros::NodeHandle& pnh);

}  // namespace listereo::nodelets
