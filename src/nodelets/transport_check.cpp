#include "transport_check.h"

namespace listereo::nodelets {
namespace {

// "pkg/name" -> "name": the lookup names carry the plugin's package.
std::string transportName(const std::string& lookup_name) {
  const auto slash = lookup_name.rfind('/');
  return slash == std::string::npos ? lookup_name : lookup_name.substr(slash + 1);
}

}  // namespace

TransportChoice chooseTransport(const std::string& requested, const std::vector<std::string>& loadable) {
  std::string available;
  for (const std::string& l : loadable) {
    if (transportName(l) == requested) return {requested, ""};
    available += (available.empty() ? "" : ", ") + transportName(l);
  }
  if (requested == "raw") return {"raw", ""};  // built into image_transport
  return {"raw", "image_transport plugin '" + requested + "' is not installed (loadable: " +
                     (available.empty() ? "none" : available) + "; for 'compressed' install compressed_image_transport"
                     "): subscribing with 'raw' instead"};
}

}  // namespace listereo::nodelets
