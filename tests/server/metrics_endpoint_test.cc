// --metrics_address: refused before anything listens when it is no
// address, or taken; served in process on an ephemeral loopback port. The
// values of the exposition are checked end to end by MetricsScrape
// (tests/server/metrics_scrape_test.py).
#include "server/metrics_endpoint.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/metrics/text_format.h"
#include "server/perception_server.h"

// Last: its <resolv.h> defines _res, a name Eigen's headers use.
#include <httplib.h>

namespace uavtrack::server {
namespace {

using ::testing::HasSubstr;

absl::Status StartWithMetricsAt(const std::string& metrics_address) {
  ServerOptions options;
  options.address = "127.0.0.1:0";
  options.metrics_address = metrics_address;
  options.log = nullptr;
  return PerceptionServer::Start(options).status();
}

TEST(MetricsEndpointTest, ABadMetricsAddressIsRefusedNamingIt) {
  for (const std::string bad : {"127.0.0.1", "127.0.0.1:65536", "127.0.0.1:x", "::1:0", "[::1:0", ":0"}) {
    const absl::Status status = StartWithMetricsAt(bad);
    EXPECT_TRUE(absl::IsInvalidArgument(status)) << bad << ": " << status;
    EXPECT_THAT(status.message(), HasSubstr("metrics_address \"" + bad + "\"")) << bad;
  }
}

TEST(MetricsEndpointTest, APortInUseIsUnavailable) {
  absl::StatusOr<std::unique_ptr<MetricsEndpoint>> first = MetricsEndpoint::Start("127.0.0.1:0", [] { return ""; });
  ASSERT_TRUE(first.ok()) << first.status();
  const absl::Status second = StartWithMetricsAt("127.0.0.1:" + std::to_string((*first)->port()));
  EXPECT_TRUE(absl::IsUnavailable(second)) << second;
}

TEST(MetricsEndpointTest, ServesTheRegistryAtSlashMetricsOnly) {
  ServerOptions options;
  options.address = "127.0.0.1:0";
  options.metrics_address = "127.0.0.1:0";
  options.log = nullptr;
  absl::StatusOr<std::unique_ptr<PerceptionServer>> server = PerceptionServer::Start(options);
  ASSERT_TRUE(server.ok()) << server.status();
  ASSERT_GT((*server)->metrics_port(), 0);
  EXPECT_EQ((*server)->metrics_url(), "http://127.0.0.1:" + std::to_string((*server)->metrics_port()) + "/metrics");
  httplib::Client http("127.0.0.1", (*server)->metrics_port());
  const httplib::Result scraped = http.Get("/metrics");
  ASSERT_TRUE(scraped) << httplib::to_string(scraped.error());
  EXPECT_EQ(scraped->status, 200);
  EXPECT_EQ(scraped->get_header_value("Content-Type"), metrics::kTextFormatContentType);
  EXPECT_EQ(scraped->body, (*server)->metrics().Render());
  EXPECT_THAT(scraped->body, HasSubstr("\nuavtrack_sessions_open 0\n"));
  const httplib::Result other = http.Get("/");
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 404);
  // Gone once the server has shut down.
  (*server)->Shutdown();
  EXPECT_FALSE(httplib::Client("127.0.0.1", (*server)->metrics_port()).Get("/metrics"));
}

}  // namespace
}  // namespace uavtrack::server
