#pragma once
/// @file dynamic_reconfigure for the node (cfg/ListereoNode.cfg): each request goes through the start-up
/// checks over the running values (checkReconfiguration); an accepted one is handed on, a refused one is
/// reported and answered with the running values.

#include <cstdint>
#include <functional>
#include <string>

#include <dynamic_reconfigure/server.h>

#include "parameter_server.h"

namespace listereo::nodelets {

class Reconfiguration {
 public:
  using Accepted = std::function<void(const NodeParameters& values)>;
  using Refused = std::function<void(const std::string& error)>;
  /// Serves under `pnh`, starting from the values on the parameter server (`running`, those checked at start-up):
  /// calls `on_accepted` once from here. Requests come on the server's thread, one at a time.
  Reconfiguration(const ros::NodeHandle& pnh, ParamValues running, Accepted on_accepted, Refused on_refused);

 private:
  void reconfigure(ListereoNodeConfig& config, std::uint32_t level);

  ParamValues running_;  ///< the values in force
  ListereoNodeConfig accepted_ = ListereoNodeConfig::__getDefault__();  ///< the last accepted request
  Accepted on_accepted_;
  Refused on_refused_;
  dynamic_reconfigure::Server<ListereoNodeConfig> server_;  // last: no request while the members above go
};

}  // namespace listereo::nodelets
