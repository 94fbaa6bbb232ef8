#include "lib/config/proto_file.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::config {
namespace {

using ::testing::HasSubstr;

TEST(ProtoFileTest, DetectsTheFormat) {
  EXPECT_EQ(DetectFormat("a.json", "x: 1"), ProtoFormat::kJson);
  EXPECT_EQ(DetectFormat("a.txtpb", "  \n{\"a\": 1}"), ProtoFormat::kJson);
  EXPECT_EQ(DetectFormat("a.cfg", "roi { h_min: 1 }"), ProtoFormat::kText);
}

TEST(ProtoFileTest, TextErrorsCarryLineAndColumn) {
  v1::DetectorConfig c;
  const absl::Status s = ParseProto("roi { h_min: -5 }\nclustering { eps: 1 }\n", ProtoFormat::kText, &c);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("2:"));
  EXPECT_THAT(s.message(), HasSubstr("eps"));
}

TEST(ProtoFileTest, WrongTypeIsAnError) {
  v1::DetectorConfig c;
  EXPECT_FALSE(ParseProto("clustering { min_pts: 2.5 }", ProtoFormat::kText, &c).ok());
  EXPECT_FALSE(ParseProto(R"({"clustering": {"minPts": "many"}})", ProtoFormat::kJson, &c).ok());
  EXPECT_FALSE(ParseProto("clustering { eps_mode: SOMETIMES }", ProtoFormat::kText, &c).ok());
}

TEST(ProtoFileTest, ParsingClearsThePreviousContent) {
  v1::DetectorConfig c;
  c.set_max_points(5);
  ASSERT_TRUE(ParseProto("roi { h_min: -5 }", ProtoFormat::kText, &c).ok());
  EXPECT_FALSE(c.has_max_points());
}

TEST(ProtoFileTest, TextRoundTrips) {
  v1::DetectorConfig c;
  c.set_preset("MR");
  c.mutable_clustering()->set_eps0(0.75);
  v1::DetectorConfig back;
  ASSERT_TRUE(ParseProto(ToText(c), ProtoFormat::kText, &back).ok());
  EXPECT_EQ(back.SerializeAsString(), c.SerializeAsString());
}

}  // namespace
}  // namespace uavtrack::config
