// The SHA-256 (FIPS 180-4) of a session's access token: what the server
// keeps of a token on disk (--state_dir), and compares a call's token with,
// so that the token itself need not be stored anywhere.
#ifndef UAVTRACK_SERVER_TOKEN_HASH_H_
#define UAVTRACK_SERVER_TOKEN_HASH_H_

#include <string>

#include "absl/strings/string_view.h"

namespace uavtrack::server {

// The 32-byte digest of `token` (OpenSSL's libcrypto, which gRPC links).
std::string TokenSha256(absl::string_view token);

// Whether the digests are equal, in time independent of where they differ:
// a token must not leak through timing.
bool SameDigest(absl::string_view a, absl::string_view b);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_TOKEN_HASH_H_
