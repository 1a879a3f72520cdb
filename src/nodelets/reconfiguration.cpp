#include "reconfiguration.h"

#include <thread>

namespace listereo::nodelets {

Reconfiguration::Reconfiguration(const ros::NodeHandle& pnh, ParamValues running, Accepted on_accepted,
                                 Refused on_refused)
    : running_(std::move(running)), on_accepted_(std::move(on_accepted)), on_refused_(std::move(on_refused)),
      server_(pnh) {
  server_.setCallback([this](ListereoNodeConfig& config, std::uint32_t level) { reconfigure(config, level); });
}

void Reconfiguration::reconfigure(ListereoNodeConfig& config, std::uint32_t) {
  const ParamValues changes = paramValuesOf(config);
  const ParameterReport checked = checkReconfiguration(running_, changes, std::thread::hardware_concurrency());
  if (!checked.ok()) {
    for (const std::string& e : checked.errors) on_refused_(e);
    config = accepted_;  // the server answers and publishes what runs
    return;
  }
  for (const auto& [name, value] : changes) running_[name] = value;
  accepted_ = config;
  on_accepted_(checked.values);
}

}  // namespace listereo::nodelets
