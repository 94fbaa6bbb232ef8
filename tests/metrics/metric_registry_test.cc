#include "lib/metrics/metric_registry.h"

#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/metrics/text_format.h"

namespace uavtrack::metrics {
namespace {

using ::testing::HasSubstr;

TEST(MetricRegistryTest, RendersEveryTypeAsTheExpositionFormatWritesIt) {
  MetricRegistry registry;
  Counter* scans = *registry.AddCounter("app_scans_total", "Scans accepted.");
  CounterFamily* refused = *registry.AddCounterFamily("app_refused_total", "Scans refused, by code.", {"code"});
  Gauge* temperature = *registry.AddGauge("app_temperature_celsius", "Temperature.");
  ASSERT_TRUE(registry.AddGaugeCallback("app_open", "Open things.", [] { return 3.0; }).ok());
  Histogram* latency = *registry.AddHistogram("app_latency_seconds", "Time per scan.", {0.0005, 0.001, 0.01});

  scans->Increment();
  scans->Increment(41);
  (*refused->WithLabels({"OUT_OF_RANGE"}))->Increment();
  (*refused->WithLabels({"INVALID_ARGUMENT"}))->Increment(2);
  temperature->Set(21.5);
  temperature->Add(-0.25);
  for (const double seconds : {0.0002, 0.0005, 0.0007, 0.02, 0.003}) latency->Observe(seconds);

  // Written by hand from the format's description and its example
  // (prometheus.io/docs/instrumenting/exposition_formats): HELP and TYPE
  // first, series in label order, buckets cumulative and increasing, +Inf
  // equal to _count. The sum is 0.0002 + 0.0005 + 0.0007 + 0.02 + 0.003 in
  // doubles, added in this order: 0.024399999999999998 (Python's repr of
  // the same sum), not 0.0244.
  EXPECT_EQ(registry.Render(),
            "# HELP app_scans_total Scans accepted.\n"
            "# TYPE app_scans_total counter\n"
            "app_scans_total 42\n"
            "# HELP app_refused_total Scans refused, by code.\n"
            "# TYPE app_refused_total counter\n"
            "app_refused_total{code=\"INVALID_ARGUMENT\"} 2\n"
            "app_refused_total{code=\"OUT_OF_RANGE\"} 1\n"
            "# HELP app_temperature_celsius Temperature.\n"
            "# TYPE app_temperature_celsius gauge\n"
            "app_temperature_celsius 21.25\n"
            "# HELP app_open Open things.\n"
            "# TYPE app_open gauge\n"
            "app_open 3\n"
            "# HELP app_latency_seconds Time per scan.\n"
            "# TYPE app_latency_seconds histogram\n"
            "app_latency_seconds_bucket{le=\"0.0005\"} 2\n"
            "app_latency_seconds_bucket{le=\"0.001\"} 3\n"
            "app_latency_seconds_bucket{le=\"0.01\"} 4\n"
            "app_latency_seconds_bucket{le=\"+Inf\"} 5\n"
            "app_latency_seconds_sum 0.024399999999999998\n"
            "app_latency_seconds_count 5\n");
}

TEST(MetricRegistryTest, EscapesLabelValuesAndHelpAsTheFormatSays) {
  MetricRegistry registry;
  CounterFamily* files =
      *registry.AddCounterFamily("msdos_file_access_total", "Help with \\ and\nnewline \"q\".", {"path", "error"});
  // The format's own example of escaping.
  (*files->WithLabels({"C:\\DIR\\FILE.TXT", "Cannot find file:\n\"FILE.TXT\""}))->Increment();
  EXPECT_EQ(
      registry.Render(),
      "# HELP msdos_file_access_total Help with \\\\ and\\nnewline \"q\".\n"
      "# TYPE msdos_file_access_total counter\n"
      "msdos_file_access_total{path=\"C:\\\\DIR\\\\FILE.TXT\",error=\"Cannot find file:\\n\\\"FILE.TXT\\\"\"} 1\n");
}

TEST(MetricRegistryTest, AnEmptyRegistryAndAnEmptyFamilyRenderOnlyWhatExists) {
  MetricRegistry registry;
  EXPECT_EQ(registry.Render(), "");
  ASSERT_TRUE(registry.AddCounterFamily("app_refused_total", "Refused.", {"code"}).ok());
  EXPECT_EQ(registry.Render(), "# HELP app_refused_total Refused.\n# TYPE app_refused_total counter\n");
}

TEST(MetricRegistryTest, ValuesAreWrittenAsGoParsesThem) {
  EXPECT_EQ(FormatSampleValue(0), "0");
  EXPECT_EQ(FormatSampleValue(12), "12");
  EXPECT_EQ(FormatSampleValue(0.1), "0.1");
  EXPECT_EQ(FormatSampleValue(1e-7), "1e-07");
  EXPECT_EQ(FormatSampleValue(-2.5), "-2.5");
  EXPECT_EQ(FormatSampleValue(0.0005), "0.0005");
  EXPECT_EQ(FormatSampleValue(0.00005), "5e-05");
  EXPECT_EQ(FormatSampleValue(1234567), "1234567");
  EXPECT_EQ(FormatSampleValue(1e21), "1e+21");
  EXPECT_EQ(FormatSampleValue(std::numeric_limits<double>::infinity()), "+Inf");
  EXPECT_EQ(FormatSampleValue(-std::numeric_limits<double>::infinity()), "-Inf");
  EXPECT_EQ(FormatSampleValue(std::nan("")), "NaN");
}

TEST(MetricRegistryTest, RefusesBadNamesDuplicatesAndBadBounds) {
  MetricRegistry registry;
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddGauge("1st", "").status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddGauge("has-dash", "").status()));
  EXPECT_TRUE(registry.AddGauge("ns:sub_ok", "").ok());  // colons are allowed in metric names
  EXPECT_TRUE(absl::IsAlreadyExists(registry.AddGauge("ns:sub_ok", "").status()));
  const absl::Status not_total = registry.AddCounter("app_scans", "").status();
  EXPECT_TRUE(absl::IsInvalidArgument(not_total));
  EXPECT_THAT(not_total.message(), HasSubstr("_total"));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddCounterFamily("a_total", "", {"__reserved"}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddCounterFamily("b_total", "", {"ns:x"}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddCounterFamily("c_total", "", {"x", "x"}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddHistogram("h1", "", {0.1, 0.1}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddHistogram("h2", "", {0.2, 0.1}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      registry.AddHistogram("h3", "", {0.1, std::numeric_limits<double>::infinity()}).status()));
  // A histogram's samples take their names: no other metric may use them.
  ASSERT_TRUE(registry.AddHistogram("latency_seconds", "", {0.1}).ok());
  EXPECT_TRUE(absl::IsAlreadyExists(registry.AddGauge("latency_seconds_count", "").status()));
  ASSERT_TRUE(registry.AddGauge("other_sum", "").ok());
  EXPECT_TRUE(absl::IsAlreadyExists(registry.AddHistogram("other", "", {1}).status()));
  EXPECT_TRUE(absl::IsInvalidArgument(registry.AddGaugeCallback("no_function", "", nullptr)));
  // The refused ones added nothing: only the three accepted are rendered.
  EXPECT_EQ(registry.Render(),
            "# HELP ns:sub_ok \n# TYPE ns:sub_ok gauge\nns:sub_ok 0\n"
            "# HELP latency_seconds \n# TYPE latency_seconds histogram\n"
            "latency_seconds_bucket{le=\"0.1\"} 0\nlatency_seconds_bucket{le=\"+Inf\"} 0\n"
            "latency_seconds_sum 0\nlatency_seconds_count 0\n"
            "# HELP other_sum \n# TYPE other_sum gauge\nother_sum 0\n");
}

TEST(MetricRegistryTest, ALabelledFamilyTakesOneValuePerLabel) {
  MetricRegistry registry;
  CounterFamily* family = *registry.AddCounterFamily("x_total", "", {"a", "b"});
  EXPECT_TRUE(absl::IsInvalidArgument(family->WithLabels({"only one"}).status()));
  // The same values are the same series.
  EXPECT_EQ(*family->WithLabels({"1", "2"}), *family->WithLabels({"1", "2"}));
}

TEST(MetricRegistryTest, HistogramBoundsAreInclusiveAndNanCountsInInf) {
  Histogram histogram({1, 2});
  for (const double v : {1.0, 2.0, 2.0000001, -5.0, std::nan("")}) histogram.Observe(v);
  const Histogram::Reading reading = histogram.Read();
  EXPECT_EQ(reading.cumulative, (std::vector<uint64_t>{2, 3, 5}));
  EXPECT_EQ(reading.count, 5u);
  EXPECT_TRUE(std::isnan(reading.sum));
}

// Updates from many threads while another scrapes: no update is lost, and
// every scrape's histogram is consistent (+Inf equal to _count).
TEST(MetricRegistryTest, ConcurrentUpdatesAreAllCounted) {
  MetricRegistry registry;
  Counter* counter = *registry.AddCounter("events_total", "");
  Gauge* gauge = *registry.AddGauge("level", "");
  Histogram* histogram = *registry.AddHistogram("seconds", "", {0.5});
  CounterFamily* family = *registry.AddCounterFamily("coded_total", "", {"code"});
  constexpr int kThreads = 4;
  constexpr int kEach = 20'000;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Counter* coded = *family->WithLabels({t % 2 == 0 ? "even" : "odd"});
      for (int i = 0; i < kEach; ++i) {
        counter->Increment();
        gauge->Add(1);
        histogram->Observe(i % 2 == 0 ? 0.25 : 1.0);
        coded->Increment();
      }
    });
  }
  bool consistent = true;
  std::thread scraper([&] {
    for (int i = 0; i < 200; ++i) {
      const Histogram::Reading reading = histogram->Read();
      consistent = consistent && reading.cumulative.back() == reading.count;
      registry.Render();
    }
  });
  for (std::thread& thread : threads) thread.join();
  scraper.join();
  EXPECT_TRUE(consistent);
  EXPECT_EQ(counter->value(), uint64_t{kThreads * kEach});
  EXPECT_EQ(gauge->value(), double{kThreads * kEach});
  const Histogram::Reading reading = histogram->Read();
  EXPECT_EQ(reading.cumulative, (std::vector<uint64_t>{kThreads * kEach / 2, kThreads * kEach}));
  EXPECT_EQ(reading.sum, kThreads * kEach / 2 * 0.25 + kThreads * kEach / 2 * 1.0);
  EXPECT_THAT(registry.Render(), HasSubstr("coded_total{code=\"even\"} 40000\ncoded_total{code=\"odd\"} 40000\n"));
}

}  // namespace
}  // namespace uavtrack::metrics
