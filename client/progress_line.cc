#include "client/progress_line.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace uavtrack::client {

std::string ProgressLine(size_t sent, size_t total, double elapsed_s, int columns, absl::string_view ending) {
  constexpr int kMaxBar = 40;
  constexpr int kMinBar = 10;
  const int width = (columns > 0 ? columns : 80) - 1;
  // A rate over the first half second is mostly noise (the first scan
  // goes at once): none is shown before.
  constexpr double kMinElapsed = 0.5;
  std::string text = absl::StrFormat("%zu/%zu scans", sent, total);
  if (elapsed_s >= kMinElapsed) {
    const double rate = static_cast<double>(sent) / elapsed_s;
    absl::StrAppendFormat(&text, "  %.1f scans/s", rate);
    if (ending.empty() && rate > 0) {
      absl::StrAppendFormat(&text, "  ETA %.0f s", static_cast<double>(total - std::min(sent, total)) / rate);
    }
  }
  if (!ending.empty()) absl::StrAppend(&text, "  ", ending);
  // "[" bar "] " before the text.
  const int bar = std::min(kMaxBar, width - static_cast<int>(text.size()) - 3);
  if (bar < kMinBar) return text.substr(0, std::max(width, 0));
  const int filled = total == 0 ? bar : static_cast<int>(static_cast<double>(bar) * std::min(sent, total) / total);
  return absl::StrCat("[", std::string(filled, '#'), std::string(bar - filled, ' '), "] ", text);
}

}  // namespace uavtrack::client
