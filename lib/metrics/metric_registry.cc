#include "lib/metrics/metric_registry.h"

#include <cmath>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "lib/metrics/text_format.h"

namespace uavtrack::metrics {
namespace {

// One sample line: name, labels ({a="x",b="y"}, or nothing), value.
void AppendSample(std::string* out, absl::string_view name, absl::string_view labels, absl::string_view value) {
  absl::StrAppend(out, name, labels, " ", value, "\n");
}

std::string LabelText(const std::vector<std::string>& names, const std::vector<std::string>& values) {
  if (names.empty()) return "";
  std::string text = "{";
  for (size_t i = 0; i < names.size(); ++i) {
    absl::StrAppend(&text, i == 0 ? "" : ",", names[i], "=\"", EscapeLabelValue(values[i]), "\"");
  }
  return text + "}";
}

class CounterMetric final : public MetricFamily {
 public:
  using MetricFamily::MetricFamily;
  Counter& counter() { return counter_; }

 private:
  void RenderSamples(std::string* out) const override { AppendSample(out, name(), "", absl::StrCat(counter_.value())); }
  Counter counter_;
};

class GaugeMetric final : public MetricFamily {
 public:
  using MetricFamily::MetricFamily;
  Gauge& gauge() { return gauge_; }

 private:
  void RenderSamples(std::string* out) const override {
    AppendSample(out, name(), "", FormatSampleValue(gauge_.value()));
  }
  Gauge gauge_;
};

class GaugeCallbackMetric final : public MetricFamily {
 public:
  GaugeCallbackMetric(std::string name, std::string help, std::function<double()> read)
      : MetricFamily(std::move(name), std::move(help), "gauge"), read_(std::move(read)) {}

 private:
  void RenderSamples(std::string* out) const override { AppendSample(out, name(), "", FormatSampleValue(read_())); }
  const std::function<double()> read_;
};

class HistogramMetric final : public MetricFamily {
 public:
  HistogramMetric(std::string name, std::string help, std::vector<double> upper_bounds)
      : MetricFamily(std::move(name), std::move(help), "histogram"), histogram_(std::move(upper_bounds)) {}
  Histogram& histogram() { return histogram_; }

 private:
  // Buckets in increasing order of `le`, +Inf last and equal to _count, as
  // the format requires.
  void RenderSamples(std::string* out) const override {
    const Histogram::Reading reading = histogram_.Read();
    const std::vector<double>& bounds = histogram_.upper_bounds();
    const std::string bucket = absl::StrCat(name(), "_bucket");
    for (size_t i = 0; i < reading.cumulative.size(); ++i) {
      const std::string le = i < bounds.size() ? FormatSampleValue(bounds[i]) : "+Inf";
      AppendSample(out, bucket, absl::StrCat("{le=\"", le, "\"}"), absl::StrCat(reading.cumulative[i]));
    }
    AppendSample(out, absl::StrCat(name(), "_sum"), "", FormatSampleValue(reading.sum));
    AppendSample(out, absl::StrCat(name(), "_count"), "", absl::StrCat(reading.count));
  }
  Histogram histogram_;
};

absl::Status CheckCounterName(absl::string_view name) {
  if (absl::EndsWith(name, "_total")) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("counter \"", name, "\": a counter's name ends in _total"));
}

absl::Status CheckLabelNames(absl::string_view metric, const std::vector<std::string>& label_names) {
  std::set<std::string> seen;
  for (const std::string& label : label_names) {
    if (!IsValidLabelName(label)) {
      return absl::InvalidArgumentError(absl::StrCat(metric, ": \"", label, "\" is no label name"));
    }
    if (!seen.insert(label).second) {
      return absl::InvalidArgumentError(absl::StrCat(metric, ": label \"", label, "\" named twice"));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckBounds(absl::string_view metric, const std::vector<double>& bounds) {
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (!std::isfinite(bounds[i]) || (i > 0 && bounds[i] <= bounds[i - 1])) {
      return absl::InvalidArgumentError(
          absl::StrCat(metric, ": bucket bounds must be finite and strictly increasing (+Inf is implied); bound ", i,
                       " is ", FormatSampleValue(bounds[i])));
    }
  }
  return absl::OkStatus();
}

}  // namespace

void MetricFamily::Render(std::string* out) const {
  absl::StrAppend(out, "# HELP ", name_, " ", EscapeHelp(help_), "\n", "# TYPE ", name_, " ", type_, "\n");
  RenderSamples(out);
}

absl::StatusOr<Counter*> CounterFamily::WithLabels(const std::vector<std::string>& values) {
  if (values.size() != label_names_.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(name(), ": ", values.size(), " label values for ", label_names_.size(), " labels"));
  }
  absl::MutexLock lock(&mutex_);
  std::unique_ptr<Counter>& counter = series_[values];
  if (counter == nullptr) counter = std::make_unique<Counter>();
  return counter.get();
}

void CounterFamily::RenderSamples(std::string* out) const {
  absl::MutexLock lock(&mutex_);
  for (const auto& [values, counter] : series_) {
    AppendSample(out, name(), LabelText(label_names_, values), absl::StrCat(counter->value()));
  }
}

absl::Status MetricRegistry::ReserveLocked(const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (!IsValidMetricName(name)) return absl::InvalidArgumentError(absl::StrCat("\"", name, "\" is no metric name"));
    if (names_.count(name) > 0) return absl::AlreadyExistsError(absl::StrCat("metric \"", name, "\" exists already"));
  }
  names_.insert(names.begin(), names.end());
  return absl::OkStatus();
}

template <typename Family>
absl::StatusOr<Family*> MetricRegistry::Add(const std::vector<std::string>& names, std::unique_ptr<Family> family) {
  absl::MutexLock lock(&mutex_);
  if (absl::Status reserved = ReserveLocked(names); !reserved.ok()) return reserved;
  Family* added = family.get();
  families_.push_back(std::move(family));
  return added;
}

absl::StatusOr<Counter*> MetricRegistry::AddCounter(absl::string_view name, absl::string_view help) {
  if (absl::Status valid = CheckCounterName(name); !valid.ok()) return valid;
  absl::StatusOr<CounterMetric*> added =
      Add({std::string(name)}, std::make_unique<CounterMetric>(std::string(name), std::string(help), "counter"));
  if (!added.ok()) return added.status();
  return &(*added)->counter();
}

absl::StatusOr<CounterFamily*> MetricRegistry::AddCounterFamily(absl::string_view name, absl::string_view help,
                                                                std::vector<std::string> label_names) {
  if (absl::Status valid = CheckCounterName(name); !valid.ok()) return valid;
  if (absl::Status valid = CheckLabelNames(name, label_names); !valid.ok()) return valid;
  return Add({std::string(name)},
             std::make_unique<CounterFamily>(std::string(name), std::string(help), std::move(label_names)));
}

absl::StatusOr<Gauge*> MetricRegistry::AddGauge(absl::string_view name, absl::string_view help) {
  absl::StatusOr<GaugeMetric*> added =
      Add({std::string(name)}, std::make_unique<GaugeMetric>(std::string(name), std::string(help), "gauge"));
  if (!added.ok()) return added.status();
  return &(*added)->gauge();
}

absl::Status MetricRegistry::AddGaugeCallback(absl::string_view name, absl::string_view help,
                                              std::function<double()> read) {
  if (!read) return absl::InvalidArgumentError(absl::StrCat("gauge \"", name, "\": no function to read it"));
  return Add({std::string(name)},
             std::make_unique<GaugeCallbackMetric>(std::string(name), std::string(help), std::move(read)))
      .status();
}

absl::StatusOr<Histogram*> MetricRegistry::AddHistogram(absl::string_view name, absl::string_view help,
                                                        std::vector<double> upper_bounds) {
  if (absl::Status valid = CheckBounds(name, upper_bounds); !valid.ok()) return valid;
  const std::string base(name);
  absl::StatusOr<HistogramMetric*> added =
      Add({base, base + "_bucket", base + "_sum", base + "_count"},
          std::make_unique<HistogramMetric>(base, std::string(help), std::move(upper_bounds)));
  if (!added.ok()) return added.status();
  return &(*added)->histogram();
}

std::string MetricRegistry::Render() const {
  std::vector<const MetricFamily*> families;
  {
    absl::MutexLock lock(&mutex_);
    for (const std::unique_ptr<MetricFamily>& family : families_) families.push_back(family.get());
  }
  std::string out;
  for (const MetricFamily* family : families) family->Render(&out);
  return out;
}

}  // namespace uavtrack::metrics
