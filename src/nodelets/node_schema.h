#pragma once
/// @file The node's parameter schema: every private parameter of the dense-depth node, once, with
/// its type, default, unit, range and doc (options::Fields over NodeParameters). The checks of
/// node_parameters.h read by it; config/listereo.yaml, config/pipeline.yaml, cfg/ListereoNode.cfg
/// and the README's parameter table are rendered from it (parameter_files.h, listereo_params).

#include "listereo/util/options.h"
#include "node_parameters.h"

namespace listereo::nodelets {

/// Every parameter, referring to `p`'s fields, in the order the docs list them: the node's own and
/// the pipeline's (pipelineFields, the rows marked P). runtime(): may change while the node runs.
util::options::Fields nodeFields(NodeParameters& p);

/// The node's defaults: a default NodeParameters, listed (a copy the returned fields refer to).
struct NodeDefaults {
  NodeParameters values;
  util::options::Fields fields = nodeFields(values);
  NodeDefaults() = default;
  NodeDefaults(const NodeDefaults&) = delete;  // the fields refer to this one's values
};

}  // namespace listereo::nodelets
