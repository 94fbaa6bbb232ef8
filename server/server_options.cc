#include "server/server_options.h"

#include <cstdio>
#include <string>

#include "absl/strings/str_cat.h"
#include "server/session_id.h"

namespace uavtrack::server {

EventLog StderrEventLog() {
  return [](absl::string_view line) {
    const std::string stamped =
        absl::StrCat(absl::FormatTime("%Y-%m-%dT%H:%M:%E3SZ", absl::Now(), absl::UTCTimeZone()), " ", line, "\n");
    std::fputs(stamped.c_str(), stderr);
  };
}

absl::Status ValidateServerOptions(const ServerOptions& options) {
  const auto at_least_one = [](const char* name, int value) {
    return value >= 1 ? absl::OkStatus()
                      : absl::InvalidArgumentError(absl::StrCat(name, " must be >= 1, not ", value));
  };
  for (const absl::Status& status :
       {at_least_one("max_sessions", options.max_sessions),
        at_least_one("max_subscribers_per_session", options.max_subscribers_per_session),
        at_least_one("max_points_per_scan", options.max_points_per_scan),
        at_least_one("max_sensors_per_session", options.max_sensors_per_session),
        at_least_one("max_message_bytes", options.max_message_bytes),
        at_least_one("checkpoint_every_scans", options.checkpoint_every_scans)}) {
    if (!status.ok()) return status;
  }
  if (options.worker_threads < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("worker_threads must be >= 0 (0: one per hardware thread), not ", options.worker_threads));
  }
  if (options.idle_timeout <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError("idle_timeout must be positive (inf keeps sessions until closed)");
  }
  if (options.shutdown_grace < absl::ZeroDuration()) {
    return absl::InvalidArgumentError("shutdown_grace must not be negative");
  }
  if (options.checkpoint_interval <= absl::ZeroDuration()) {
    return absl::InvalidArgumentError("checkpoint_interval must be positive (inf: by checkpoint_every_scans only)");
  }
  const TlsFiles& tls = options.tls;
  if (tls.enabled() && (tls.certificate_chain.empty() || tls.private_key.empty())) {
    return absl::InvalidArgumentError("tls_cert and tls_key go together: set both for TLS");
  }
  if (!tls.client_ca.empty() && !tls.enabled()) {
    return absl::InvalidArgumentError("tls_client_ca (mutual TLS) needs tls_cert and tls_key");
  }
  if (!options.advertise_address.empty()) {
    if (absl::Status valid = ValidateReplicaAddress(options.advertise_address); !valid.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("advertise_address: ", valid.message()));
    }
  } else if (DefaultAdvertiseAddress(options.address, 1).empty()) {
    // Checked with any port: the bound one is known only once listening.
    return absl::InvalidArgumentError(absl::StrCat("address \"", options.address,
                                                   "\" is no <host>:<port> clients could dial; set advertise_address"));
  }
  return absl::OkStatus();
}

std::string AdvertiseAddressFrom(absl::string_view flag, const char* environment) {
  if (!flag.empty()) return std::string(flag);
  return environment == nullptr ? "" : environment;
}

}  // namespace uavtrack::server
