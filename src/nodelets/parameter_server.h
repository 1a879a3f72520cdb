#pragma once
/// @file The node's private parameters as ParamValues (node_parameters.h): the thin ROS side.

#include <ros/node_handle.h>

// Generated from cfg/ListereoNode.cfg (dynamic_reconfigure).
#include "listereo/ListereoNodeConfig.h"
#include "node_parameters.h"

namespace listereo::nodelets {

/// Every parameter under `pnh`'s namespace, by its name relative to it ("queue_size",
/// "compressed/format").
ParamValues privateParameters(const ros::NodeHandle& pnh);

/// A dynamic_reconfigure request (cfg/ListereoNode.cfg) as ParamValues, every key of the cfg with
/// its type, for checkReconfiguration.
ParamValues paramValuesOf(const ListereoNodeConfig& config);

}  // namespace listereo::nodelets
