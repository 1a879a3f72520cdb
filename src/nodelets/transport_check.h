#pragma once
/// @file The image transport the nodelet subscribes with, checked at start-up: image_transport
/// throws from subscribe() when a plugin is missing (e.g. `compressed` on Debian 12, which ships
/// none), and an exception out of a subscriber-connect callback aborts the whole nodelet manager.

#include <string>
#include <vector>

namespace listereo::nodelets {

struct TransportChoice {
  std::string transport;  ///< what to subscribe with: the requested one, or "raw"
  std::string error;      ///< empty, or why the requested transport was replaced by raw
};

/// `requested` ("raw", "compressed", ...) when `loadable` (ImageTransport::getLoadableTransports(),
/// names like "image_transport/raw" or "compressed_image_transport/compressed") offers it, else raw
/// with an error naming the missing plugin and what is available.
TransportChoice chooseTransport(const std::string& requested, const std::vector<std::string>& loadable);

}  // namespace listereo::nodelets
