#include "client/station/web_assets.h"

namespace uavtrack::client {

const WebAsset* FindWebAsset(absl::string_view path) {
  if (path == "/") path = "/index.html";
  for (const WebAsset& asset : WebAssets()) {
    if (path == asset.path) return &asset;
  }
  return nullptr;
}

}  // namespace uavtrack::client
