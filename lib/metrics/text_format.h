// The pieces of Prometheus' text exposition format, version 0.0.4
// (prometheus.io/docs/instrumenting/exposition_formats, "Text format
// details"): names, escaping and numbers. MetricRegistry::Render puts them
// together.
#ifndef UAVTRACK_METRICS_TEXT_FORMAT_H_
#define UAVTRACK_METRICS_TEXT_FORMAT_H_

#include <string>

#include "absl/strings/string_view.h"

namespace uavtrack::metrics {

// What a scrape answers with: the format's Content-Type, its version named
// (a missing version means the newest format, which need not be this one).
inline constexpr char kTextFormatContentType[] = "text/plain; version=0.0.4; charset=utf-8";

// A metric name of the Prometheus data model
// (prometheus.io/docs/concepts/data_model): [a-zA-Z_:][a-zA-Z0-9_:]*.
bool IsValidMetricName(absl::string_view name);
// A label name: [a-zA-Z_][a-zA-Z0-9_]*, and not starting with "__",
// which Prometheus reserves for its own labels.
bool IsValidLabelName(absl::string_view name);

// A HELP line's docstring: backslash and line feed escaped as \\ and \n.
std::string EscapeHelp(absl::string_view help);
// A label value between its double quotes: backslash, double quote and line
// feed escaped as \\, \" and \n.
std::string EscapeLabelValue(absl::string_view value);

// A sample value as Go's strconv.ParseFloat reads it, which the format
// names: the shortest digits that read back as the same double, positional
// for magnitudes from 1e-4 to below 1e21 ("0.0005", "12", "0.1"),
// exponential beyond ("1e-07"), and "+Inf", "-Inf", "NaN".
std::string FormatSampleValue(double value);

}  // namespace uavtrack::metrics

#endif  // UAVTRACK_METRICS_TEXT_FORMAT_H_
