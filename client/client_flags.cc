#include "client/client_flags.h"

#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/strings/match.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/config/tracker_config.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "host:port of uavtrack_server.");
ABSL_FLAG(std::string, tls_ca, "", "PEM CA certificate that signed the server's: turns TLS on.");
ABSL_FLAG(std::string, tls_cert, "", "PEM client certificate, for a server that asks for mutual TLS (with --tls_key).");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_server_name, "",
          "Name the server's certificate carries, when it is not --server's host (e.g. dialling an IP).");
ABSL_FLAG(std::string, preset, uavtrack::config::kDefaultPreset,
          "Detector preset of a session this program creates (SM SM_L3, or the paper's O A B C D S1 S4 MR A_s "
          "B_s C_s). Ignored with --detector_config.");
ABSL_FLAG(std::string, detector_config, "", "Detector config file (protobuf text or JSON) of a session created here.");
ABSL_FLAG(std::string, tracker_config, "", "Tracker config file (protobuf text or JSON). Empty: defaults.");
ABSL_FLAG(std::vector<std::string>, expected_sensors, {},
          "Sensor ids a session created here waits for from its first scan (several observers), comma-separated.");

namespace uavtrack::client {

ConnectionOptions ConnectionFromFlags(const SessionTicket* ticket) {
  ConnectionOptions options;
  options.address = absl::GetFlag(FLAGS_server);
  // A server listening on all interfaces without --advertise_address names
  // itself 0.0.0.0 or [::], which is no address to dial: --server then.
  if (ticket != nullptr && !ticket->owner_address.empty() && !absl::StartsWith(ticket->owner_address, "0.0.0.0:") &&
      !absl::StartsWith(ticket->owner_address, "[::]:")) {
    options.address = ticket->owner_address;
  }
  options.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  options.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  return options;
}

absl::StatusOr<v1::SessionConfig> SessionConfigFromFlags() {
  v1::SessionConfig config;
  if (!absl::GetFlag(FLAGS_detector_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_detector(),
                              config::LoadDetectorConfig(absl::GetFlag(FLAGS_detector_config)));
  } else {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_detector(), config::DetectorPreset(absl::GetFlag(FLAGS_preset)));
  }
  if (!absl::GetFlag(FLAGS_tracker_config).empty()) {
    UAVTRACK_ASSIGN_OR_RETURN(*config.mutable_tracker(), config::LoadTrackerConfig(absl::GetFlag(FLAGS_tracker_config)));
  }
  for (const std::string& sensor : absl::GetFlag(FLAGS_expected_sensors)) config.add_expected_sensors(sensor);
  return config;
}

}  // namespace uavtrack::client
