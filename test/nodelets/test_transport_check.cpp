#include <gtest/gtest.h>

#include "transport_check.h"

using listereo::nodelets::chooseTransport;

TEST(TransportCheck, LoadableTransportIsKept) {
  const auto c = chooseTransport("compressed", {"image_transport/raw", "compressed_image_transport/compressed"});
  EXPECT_EQ(c.transport, "compressed");
  EXPECT_TRUE(c.error.empty());
}

// Debian 12 ships only raw: asking for compressed must fall back with an error naming it.
TEST(TransportCheck, MissingPluginFallsBackToRawNamingIt) {
  const auto c = chooseTransport("compressed", {"image_transport/raw"});
  EXPECT_EQ(c.transport, "raw");
  EXPECT_NE(c.error.find("'compressed'"), std::string::npos) << c.error;
  EXPECT_NE(c.error.find("loadable: raw"), std::string::npos) << c.error;
}

TEST(TransportCheck, RawNeedsNoPlugin) {
  const auto c = chooseTransport("raw", {});
  EXPECT_EQ(c.transport, "raw");
  EXPECT_TRUE(c.error.empty());
}
