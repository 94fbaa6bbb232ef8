// The web map's page and what it loads (client/web/), embedded in the binary
// at build time (client/embed_web_assets.cmake), so that the ground station
// serves them with nothing installed beside it.
#ifndef UAVTRACK_CLIENT_STATION_WEB_ASSETS_H_
#define UAVTRACK_CLIENT_STATION_WEB_ASSETS_H_

#include <cstddef>

#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace uavtrack::client {

struct WebAsset {
  const char* path;          // "/index.html"
  const char* content_type;  // "text/html; charset=utf-8"
  const unsigned char* bytes;
  size_t size;
};

// Every embedded file (the generated web_assets_data.cc).
absl::Span<const WebAsset> WebAssets();

// The file served at `path` ("/" is "/index.html"); nullptr for any other.
const WebAsset* FindWebAsset(absl::string_view path);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_WEB_ASSETS_H_
