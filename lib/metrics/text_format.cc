#include "lib/metrics/text_format.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"

namespace uavtrack::metrics {
namespace {

bool IsNameStart(char c, bool colon_allowed) {
  return absl::ascii_isalpha(c) || c == '_' || (colon_allowed && c == ':');
}

bool IsName(absl::string_view name, bool colon_allowed) {
  if (name.empty() || !IsNameStart(name[0], colon_allowed)) return false;
  for (const char c : name.substr(1)) {
    if (!IsNameStart(c, colon_allowed) && !absl::ascii_isdigit(c)) return false;
  }
  return true;
}

// `text` with backslash and line feed escaped, and double quotes too when
// `quotes`.
std::string EscapeText(absl::string_view text, bool quotes) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '"' && quotes) {
      out += "\\\"";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

bool IsValidMetricName(absl::string_view name) { return IsName(name, /*colon_allowed=*/true); }

bool IsValidLabelName(absl::string_view name) {
  return IsName(name, /*colon_allowed=*/false) && !absl::StartsWith(name, "__");
}

std::string EscapeHelp(absl::string_view help) { return EscapeText(help, /*quotes=*/false); }

std::string EscapeLabelValue(absl::string_view value) { return EscapeText(value, /*quotes=*/true); }

std::string FormatSampleValue(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "+Inf" : "-Inf";
  // The shortest digits that read back as `value`; positional from 1e-4
  // on, so bucket bounds read as people write them ("0.0005", where the
  // shortest text overall, io::FormatDouble's, is "5e-04"), exponential
  // below that and from 1e21 (where positional would be 22 digits long).
  char buffer[64];
  const std::to_chars_result scientific =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::scientific);
  // "d.ddde+XX" or "d.ddde-XX"; from_chars takes a minus sign, not a plus.
  const char* sign = std::find(buffer, scientific.ptr, 'e') + 1;
  int exponent = 0;
  std::from_chars(*sign == '+' ? sign + 1 : sign, scientific.ptr, exponent);
  if (exponent < -4 || exponent >= 21) return std::string(buffer, scientific.ptr);
  const std::to_chars_result fixed = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed);
  return std::string(buffer, fixed.ptr);
}

}  // namespace uavtrack::metrics
