// The decoders of lib/rosmsg/decode.h on messages written by independent
// serializers: genpy (ROS 1) and @foxglove/rosmsg2-serialization (CDR), see
// tests/fixtures/rosmsg/. Each decoded value is checked against what the
// writers were given (values.json; the point formula below), under the
// definitions the writers used and under the built-in ones. Malformed
// input: every truncation of every fixture, hostile counts, broken clouds.
#include "lib/rosmsg/decode.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/rosmsg/message_reader.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::rosmsg {
namespace {

using ::testing::HasSubstr;
using testing_util::IsOk;
using testing_util::StatusIs;

// values.json.
constexpr int64_t kStampNs = 1'700'000'000'123'456'789;
constexpr int kPoints = 50;
constexpr int64_t kCustomTimebaseAfterStampNs = 5000;

std::string FixturePath(const std::string& relative) {
  const char* root = std::getenv("UAVTRACK_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/tests/fixtures/rosmsg/" + relative;
}

std::vector<uint8_t> FixtureBytes(const std::string& relative) {
  std::ifstream in(FixturePath(relative), std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << FixturePath(relative);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

struct Fixture {
  MessageSchema schema;
  std::vector<uint8_t> bytes;
};

// ros1/<name> or ros2/<name>: its bytes and its stored definition.
Fixture LoadFixture(Encoding encoding, const std::string& name, const std::string& type) {
  const std::string dir = encoding == Encoding::kRos1 ? "ros1/" : "ros2/";
  const std::vector<uint8_t> text = FixtureBytes(dir + name + ".msg");
  absl::StatusOr<MessageSchema> schema =
      MessageSchema::Parse(type, std::string(text.begin(), text.end()), encoding);
  EXPECT_TRUE(schema.ok()) << schema.status();
  if (!schema.ok()) schema = MessageSchema::Parse("std_msgs/Header", "", encoding);
  return {*std::move(schema), FixtureBytes(dir + name + ".bin")};
}

// Point i as both writers make it.
LidarPoint ExpectedPoint(int i) {
  return {(i % 17) * 0.5f - 4.0f, (i % 5) * 0.25f + 1.0f, i * 0.125f - 2.0f, static_cast<float>((i * 7) % 256)};
}
uint32_t ExpectedOffsetNs(int i) { return static_cast<uint32_t>(i * 1000 + 17); }

void ExpectPoints(const Scan& scan, const std::vector<int>& indices) {
  ASSERT_EQ(scan.points.size(), indices.size());
  for (size_t k = 0; k < indices.size(); ++k) {
    const LidarPoint expected = ExpectedPoint(indices[k]);
    EXPECT_EQ(scan.points[k].x, expected.x) << k;
    EXPECT_EQ(scan.points[k].y, expected.y) << k;
    EXPECT_EQ(scan.points[k].z, expected.z) << k;
    EXPECT_EQ(scan.points[k].intensity, expected.intensity) << k;
  }
}

std::vector<int> AllPoints() {
  std::vector<int> indices;
  for (int i = 0; i < kPoints; ++i) indices.push_back(i);
  return indices;
}

class DecodeTest : public ::testing::TestWithParam<Encoding> {
 protected:
  Fixture Load(const std::string& name, const std::string& type) { return LoadFixture(GetParam(), name, type); }
  // The type as the encoding's recordings spell it.
  static std::string Spelled(const std::string& package, const std::string& name) {
    return GetParam() == Encoding::kRos1 ? package + "/" + name : package + "/msg/" + name;
  }
};

TEST_P(DecodeTest, PointCloud2OfXyziAndOffsetTimeUsesEveryField) {
  const Fixture f = Load("cloud_xyzi_offset_time", Spelled("sensor_msgs", "PointCloud2"));
  absl::StatusOr<PointsMessage> m = DecodePoints(f.schema, f.bytes);
  ASSERT_THAT(m, IsOk());
  EXPECT_EQ(m->frame_id, "livox_frame");
  EXPECT_EQ(m->scan.t_ns, kStampNs);
  EXPECT_TRUE(m->scan.sensor_id.empty());
  ExpectPoints(m->scan, AllPoints());
  ASSERT_EQ(m->scan.time_offset_ns.size(), static_cast<size_t>(kPoints));
  for (int i = 0; i < kPoints; ++i) EXPECT_EQ(m->scan.time_offset_ns[i], ExpectedOffsetNs(i)) << i;
  absl::StatusOr<int64_t> stamp = DecodeHeaderStampNs(f.schema, f.bytes);
  ASSERT_THAT(stamp, IsOk());
  EXPECT_EQ(*stamp, kStampNs);
}

// livox_ros_driver2's PointXYZRTLT: "timestamp" float64 absolute ns, exact
// to the 256 ns a double holds at 1.7e18.
TEST_P(DecodeTest, PointCloud2OfPointXyzrtltReadsAbsoluteTimestamps) {
  const Fixture f = Load("cloud_xyzrtlt", Spelled("sensor_msgs", "PointCloud2"));
  absl::StatusOr<PointsMessage> m = DecodePoints(f.schema, f.bytes);
  ASSERT_THAT(m, IsOk());
  ExpectPoints(m->scan, AllPoints());
  ASSERT_EQ(m->scan.time_offset_ns.size(), static_cast<size_t>(kPoints));
  for (int i = 0; i < kPoints; ++i) {
    EXPECT_NEAR(static_cast<double>(m->scan.time_offset_ns[i]), ExpectedOffsetNs(i), 128.0) << i;
  }
}

// Organized (height 2, padded rows), float64 x y z, uint16 reflectivity as
// the intensity, Ouster's "t"; the NaN points (i % 7 == 3) dropped.
TEST_P(DecodeTest, OrganizedFloat64CloudDropsNanPoints) {
  const Fixture f = Load("cloud_organized_f64", Spelled("sensor_msgs", "PointCloud2"));
  absl::StatusOr<PointsMessage> m = DecodePoints(f.schema, f.bytes);
  ASSERT_THAT(m, IsOk());
  std::vector<int> kept;
  for (int i = 0; i < kPoints; ++i) {
    if (i % 7 != 3) kept.push_back(i);
  }
  ExpectPoints(m->scan, kept);
  ASSERT_EQ(m->scan.time_offset_ns.size(), kept.size());
  for (size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(m->scan.time_offset_ns[k], ExpectedOffsetNs(kept[k]));
}

TEST_P(DecodeTest, VelodyneTimeInSecondsAndTimesBeforeTheStamp) {
  const Fixture after = Load("cloud_velodyne_time", Spelled("sensor_msgs", "PointCloud2"));
  absl::StatusOr<PointsMessage> m = DecodePoints(after.schema, after.bytes);
  ASSERT_THAT(m, IsOk());
  ExpectPoints(m->scan, AllPoints());
  ASSERT_EQ(m->scan.time_offset_ns.size(), static_cast<size_t>(kPoints));
  for (int i = 0; i < kPoints; ++i) EXPECT_NEAR(m->scan.time_offset_ns[i], i * 10'000.0, 1.0) << i;
  // Points before the stamp have no offset a Scan can hold: none are kept.
  const Fixture before = Load("cloud_velodyne_time_before_stamp", Spelled("sensor_msgs", "PointCloud2"));
  m = DecodePoints(before.schema, before.bytes);
  ASSERT_THAT(m, IsOk());
  ExpectPoints(m->scan, AllPoints());
  EXPECT_TRUE(m->scan.time_offset_ns.empty());
}

TEST_P(DecodeTest, BigEndianCloudIsSwapped) {
  const Fixture f = Load("cloud_big_endian", Spelled("sensor_msgs", "PointCloud2"));
  absl::StatusOr<PointsMessage> m = DecodePoints(f.schema, f.bytes);
  ASSERT_THAT(m, IsOk());
  ExpectPoints(m->scan, AllPoints());
  ASSERT_EQ(m->scan.time_offset_ns.size(), static_cast<size_t>(kPoints));
  for (int i = 0; i < kPoints; ++i) EXPECT_EQ(m->scan.time_offset_ns[i], ExpectedOffsetNs(i));
}

void ExpectCustomMsg(const Fixture& f) {
  absl::StatusOr<PointsMessage> m = DecodePoints(f.schema, f.bytes);
  ASSERT_THAT(m, IsOk());
  EXPECT_EQ(m->frame_id, "livox_frame");
  EXPECT_EQ(m->scan.t_ns, kStampNs);
  ExpectPoints(m->scan, AllPoints());
  ASSERT_EQ(m->scan.time_offset_ns.size(), static_cast<size_t>(kPoints));
  for (int i = 0; i < kPoints; ++i) {
    EXPECT_EQ(m->scan.time_offset_ns[i], kCustomTimebaseAfterStampNs + ExpectedOffsetNs(i)) << i;
  }
}

TEST_P(DecodeTest, LivoxCustomMsg) {
  ExpectCustomMsg(Load("custom_livox2", Spelled("livox_ros_driver2", "CustomMsg")));
  if (GetParam() == Encoding::kRos1) ExpectCustomMsg(Load("custom_livox1", "livox_ros_driver/CustomMsg"));
}

// Another field order and a float64 in CustomPoint: the CDR padding of an
// element depends on its start (the writer's layout, not ours, is checked).
TEST_P(DecodeTest, CustomMsgIsReadFromItsStoredDefinition) {
  ExpectCustomMsg(Load("custom_reordered", Spelled("livox_ros_driver2", "CustomMsg")));
}

TEST_P(DecodeTest, BuiltinDefinitionsDecodeTheSameBytes) {
  for (const char* name : {"cloud_xyzrtlt", "custom_livox2"}) {
    const std::string type = std::string(name) == "custom_livox2" ? Spelled("livox_ros_driver2", "CustomMsg")
                                                                  : Spelled("sensor_msgs", "PointCloud2");
    const Fixture f = Load(name, type);
    absl::StatusOr<MessageSchema> builtin = MessageSchema::Parse(type, "", GetParam());
    ASSERT_THAT(builtin, IsOk());
    absl::StatusOr<PointsMessage> stored = DecodePoints(f.schema, f.bytes);
    absl::StatusOr<PointsMessage> known = DecodePoints(*builtin, f.bytes);
    ASSERT_THAT(stored, IsOk());
    ASSERT_THAT(known, IsOk());
    EXPECT_EQ(known->scan.time_offset_ns, stored->scan.time_offset_ns);
    ASSERT_EQ(known->scan.points.size(), stored->scan.points.size());
    EXPECT_EQ(std::memcmp(known->scan.points.data(), stored->scan.points.data(),
                          stored->scan.points.size() * sizeof(LidarPoint)),
              0);
  }
}

void ExpectPose(const StampedTransform& t, const std::vector<double>& position, const std::vector<double>& q) {
  EXPECT_EQ(t.pose.position.x(), position[0]);
  EXPECT_EQ(t.pose.position.y(), position[1]);
  EXPECT_EQ(t.pose.position.z(), position[2]);
  EXPECT_EQ(t.pose.orientation.x(), q[0]);
  EXPECT_EQ(t.pose.orientation.y(), q[1]);
  EXPECT_EQ(t.pose.orientation.z(), q[2]);
  EXPECT_EQ(t.pose.orientation.w(), q[3]);
}

TEST_P(DecodeTest, Odometry) {
  const Fixture f = Load("odometry", Spelled("nav_msgs", "Odometry"));
  absl::StatusOr<std::vector<StampedTransform>> t = DecodeTransforms(f.schema, f.bytes);
  ASSERT_THAT(t, IsOk());
  ASSERT_EQ(t->size(), 1u);
  EXPECT_EQ((*t)[0].t_ns, kStampNs);
  EXPECT_EQ((*t)[0].frame_id, "odom");
  EXPECT_EQ((*t)[0].child_frame_id, "base_link");
  ExpectPose((*t)[0], {1.5, -2.25, 3.0}, {0.1, 0.2, 0.3, 0.9273618495495703});
  EXPECT_THAT(DecodeHeaderStampNs(f.schema, f.bytes), IsOk());
}

TEST_P(DecodeTest, PoseStampedAndPoseWithCovarianceStamped) {
  for (const char* name : {"PoseStamped", "PoseWithCovarianceStamped"}) {
    const std::string file = std::string(name) == "PoseStamped" ? "pose_stamped" : "pose_with_covariance_stamped";
    const Fixture f = Load(file, Spelled("geometry_msgs", name));
    absl::StatusOr<std::vector<StampedTransform>> t = DecodeTransforms(f.schema, f.bytes);
    ASSERT_THAT(t, IsOk()) << name;
    ASSERT_EQ(t->size(), 1u);
    EXPECT_EQ((*t)[0].t_ns, kStampNs);
    EXPECT_EQ((*t)[0].frame_id, "map");
    EXPECT_EQ((*t)[0].child_frame_id, "");
    ExpectPose((*t)[0], {4.0, 5.0, 6.0}, {0.0, 0.0, 0.24740395925452294, 0.9689124217106447});
  }
}

TEST_P(DecodeTest, TfMessageWithTwoTransformsAndTransformStamped) {
  const Fixture f = Load("tf_message", Spelled("tf2_msgs", "TFMessage"));
  absl::StatusOr<std::vector<StampedTransform>> t = DecodeTransforms(f.schema, f.bytes);
  ASSERT_THAT(t, IsOk());
  ASSERT_EQ(t->size(), 2u);
  EXPECT_EQ((*t)[0].t_ns, 1'700'000'001'000'000'005);
  EXPECT_EQ((*t)[0].frame_id, "odom");
  EXPECT_EQ((*t)[0].child_frame_id, "base_link");
  ExpectPose((*t)[0], {10.0, 20.0, 30.0}, {0.0, 0.0, 0.0, 1.0});
  EXPECT_EQ((*t)[1].t_ns, 1'700'000'002'999'999'999);
  EXPECT_EQ((*t)[1].frame_id, "base_link");
  EXPECT_EQ((*t)[1].child_frame_id, "livox_frame");
  ExpectPose((*t)[1], {0.1, -0.2, 0.3}, {1.0, 0.0, 0.0, 0.0});
  // TFMessage has no header.
  EXPECT_THAT(DecodeHeaderStampNs(f.schema, f.bytes), StatusIs(absl::StatusCode::kInvalidArgument, "std_msgs/Header"));

  const Fixture one = Load("transform_stamped", Spelled("geometry_msgs", "TransformStamped"));
  absl::StatusOr<std::vector<StampedTransform>> single = DecodeTransforms(one.schema, one.bytes);
  ASSERT_THAT(single, IsOk());
  ASSERT_EQ(single->size(), 1u);
  EXPECT_EQ((*single)[0].child_frame_id, "base_link");
  ExpectPose((*single)[0], {10.0, 20.0, 30.0}, {0.0, 0.0, 0.0, 1.0});
}

// The stamp needs the header's bytes only: a bag reader indexes every scan
// by it when it opens a bag.
TEST_P(DecodeTest, HeaderStampReadsOnlyTheHeader) {
  const Fixture f = Load("cloud_xyzrtlt", Spelled("sensor_msgs", "PointCloud2"));
  // ROS 1: seq, secs, nsecs, "livox_frame" (4 + 11); CDR: 4 + sec, nanosec, 4 + 12.
  const size_t header_bytes = GetParam() == Encoding::kRos1 ? 12 + 4 + 11 : 4 + 8 + 4 + 12;
  absl::StatusOr<int64_t> stamp = DecodeHeaderStampNs(f.schema, absl::MakeConstSpan(f.bytes.data(), header_bytes));
  ASSERT_THAT(stamp, IsOk());
  EXPECT_EQ(*stamp, kStampNs);
  EXPECT_THAT(DecodeHeaderStampNs(f.schema, absl::MakeConstSpan(f.bytes.data(), header_bytes - 1)),
              StatusIs(absl::StatusCode::kInvalidArgument, "field header.frame_id"));
}

// Every strict prefix of every fixture is refused with InvalidArgument (no
// crash, no value from a cut message); the full message decodes.
TEST_P(DecodeTest, EveryTruncationIsAnError) {
  const std::vector<std::pair<std::string, std::string>> fixtures = {
      {"cloud_xyzi_offset_time", Spelled("sensor_msgs", "PointCloud2")},
      {"custom_reordered", Spelled("livox_ros_driver2", "CustomMsg")},
      {"odometry", Spelled("nav_msgs", "Odometry")},
      {"tf_message", Spelled("tf2_msgs", "TFMessage")},
      {"pose_stamped", Spelled("geometry_msgs", "PoseStamped")},
  };
  for (const auto& [name, type] : fixtures) {
    const Fixture f = Load(name, type);
    const bool points = IsPointsKind(KindOfType(type));
    for (size_t size = 0; size < f.bytes.size(); ++size) {
      const absl::Span<const uint8_t> cut(f.bytes.data(), size);
      const absl::Status status = points ? DecodePoints(f.schema, cut).status() : DecodeTransforms(f.schema, cut).status();
      ASSERT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << name << " cut to " << size << ": " << status;
      ASSERT_THAT(std::string(status.message()), HasSubstr(f.schema.root().type)) << status;
    }
  }
}

// A ROS 1 message written by hand (little-endian, packed, uint32 lengths):
// for clouds and counts no writer would make.
class Ros1Bytes {
 public:
  Ros1Bytes& U8(uint8_t v) { return Raw(&v, 1); }
  Ros1Bytes& U32(uint32_t v) { return Raw(&v, 4); }
  Ros1Bytes& U64(uint64_t v) { return Raw(&v, 8); }
  Ros1Bytes& F32(float v) { return Raw(&v, 4); }
  Ros1Bytes& F64(double v) { return Raw(&v, 8); }
  Ros1Bytes& Str(const std::string& v) { return U32(static_cast<uint32_t>(v.size())).Raw(v.data(), v.size()); }
  Ros1Bytes& Header(const std::string& frame) { return U32(1).U32(1'700'000'000).U32(5).Str(frame); }
  Ros1Bytes& Raw(const void* data, size_t size) {
    const auto* p = static_cast<const uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
    return *this;
  }
  std::vector<uint8_t> bytes;
};

struct TestField {
  std::string name;
  uint32_t offset;
  uint8_t datatype;
};

// PointCloud2 with `fields`; `data` as given.
std::vector<uint8_t> Ros1Cloud(const std::vector<TestField>& fields, uint32_t width, uint32_t point_step,
                               uint32_t row_step, const std::vector<uint8_t>& data, uint32_t height = 1) {
  Ros1Bytes b;
  b.Header("f").U32(height).U32(width).U32(static_cast<uint32_t>(fields.size()));
  for (const TestField& f : fields) b.Str(f.name).U32(f.offset).U8(f.datatype).U32(1);
  b.U8(0).U32(point_step).U32(row_step).U32(static_cast<uint32_t>(data.size())).Raw(data.data(), data.size()).U8(1);
  return b.bytes;
}

std::vector<uint8_t> Floats(const std::vector<float>& values) {
  Ros1Bytes b;
  for (float v : values) b.F32(v);
  return b.bytes;
}

MessageSchema Builtin(const std::string& type, Encoding encoding = Encoding::kRos1) {
  absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(type, "", encoding);
  EXPECT_TRUE(schema.ok()) << schema.status();
  return *std::move(schema);
}

constexpr uint8_t kInt8 = 1, kUint16 = 4, kFloat32 = 7, kNoSuchType = 9;

TEST(DecodeCloudTest, XyzOnlyAndReflectivityAsIntensity) {
  const MessageSchema schema = Builtin("sensor_msgs/PointCloud2");
  const std::vector<uint8_t> xyz = Ros1Cloud({{"z", 8, kFloat32}, {"y", 4, kFloat32}, {"x", 0, kFloat32}}, 2, 12, 24,
                                             Floats({1, 2, 3, 4, 5, 6}));
  absl::StatusOr<PointsMessage> m = DecodePoints(schema, xyz);
  ASSERT_THAT(m, IsOk());
  ASSERT_EQ(m->scan.points.size(), 2u);
  EXPECT_EQ(m->scan.points[1].x, 4.0f);
  EXPECT_EQ(m->scan.points[1].z, 6.0f);
  EXPECT_EQ(m->scan.points[1].intensity, 0.0f);
  EXPECT_TRUE(m->scan.time_offset_ns.empty());  // no time field
  EXPECT_EQ(m->scan.t_ns, 1'700'000'000'000'000'005);
  Ros1Bytes data;
  data.F32(1).F32(2).F32(3).U8(0x80).U8(0).U8(0xff).U8(0xff);  // reflectivity int8 -128, padding
  const std::vector<uint8_t> reflectivity = Ros1Cloud(
      {{"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 8, kFloat32}, {"reflectivity", 12, kInt8}}, 1, 16, 16, data.bytes);
  m = DecodePoints(schema, reflectivity);
  ASSERT_THAT(m, IsOk());
  ASSERT_EQ(m->scan.points.size(), 1u);
  EXPECT_EQ(m->scan.points[0].intensity, -128.0f);
}

TEST(DecodeCloudTest, RefusesInconsistentClouds) {
  const MessageSchema schema = Builtin("sensor_msgs/PointCloud2");
  const std::vector<TestField> xyz = {{"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 8, kFloat32}};
  const std::vector<uint8_t> six = Floats({1, 2, 3, 4, 5, 6});
  const auto code = absl::StatusCode::kInvalidArgument;
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud(xyz, 2, 12, 20, six)), StatusIs(code, "exceeds row_step 20"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud(xyz, 3, 12, 36, six)), StatusIs(code, "exceeds the 24 bytes of data"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud({{"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 10, kFloat32}}, 2, 12, 24, six)),
              StatusIs(code, "fields[2] ('z'): offset 10 + size 4 lies outside point_step 12"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud({{"x", 0, kFloat32}, {"y", 4, kFloat32}}, 2, 12, 24, six)),
              StatusIs(code, "no FLOAT32 or FLOAT64 point field 'z'"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud({{"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 8, kUint16}}, 2, 12, 24, six)),
              StatusIs(code, "point field 'z'"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud({{"x", 0, kNoSuchType}, {"y", 4, kFloat32}, {"z", 8, kFloat32}}, 2, 12, 24, six)),
              StatusIs(code, "unknown datatype 9"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud(xyz, 2, 0, 24, six)), StatusIs(code, "point_step 0"));
  // Products of uint32 beyond int64 (the fuzzer's find): refused, not overflowed.
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud(xyz, 4'215'406'592u, 2'197'848'832u, 4'000'000'000u, six)),
              StatusIs(code, "width 4215406592 x point_step 2197848832 exceeds row_step"));
  EXPECT_THAT(DecodePoints(schema, Ros1Cloud(xyz, 1, 12, 4'000'000'000u, six, 4'000'000'000u)),
              StatusIs(code, "height 4000000000 x row_step 4000000000 exceeds the 24 bytes"));
  // Four billion empty rows hold no points (and are not walked one by one).
  absl::StatusOr<PointsMessage> empty = DecodePoints(schema, Ros1Cloud(xyz, 0, 12, 0, six, 4'000'000'000u));
  ASSERT_THAT(empty, IsOk());
  EXPECT_TRUE(empty->scan.points.empty());
  // A data count larger than the bytes left: named with field and offset.
  std::vector<uint8_t> hostile = Ros1Cloud(xyz, 2, 12, 24, six);
  const size_t count_at = hostile.size() - 1 - six.size() - 4;
  hostile[count_at + 3] = 0x7f;
  EXPECT_THAT(DecodePoints(schema, hostile),
              StatusIs(code, "sensor_msgs/PointCloud2: field data: 2130706456 elements run past the end at byte " +
                                 std::to_string(count_at + 4)));
}

TEST(DecodeCloudTest, NonFinitePointsAreDroppedOnEveryPath) {
  const MessageSchema schema = Builtin("sensor_msgs/PointCloud2");
  const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
  // The LidarPoint-prefix fast path, and the general one (x y z at 4, 8, 12).
  const std::vector<uint8_t> fast =
      Ros1Cloud({{"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 8, kFloat32}, {"intensity", 12, kFloat32}}, 3, 16, 48,
                Floats({1, 2, 3, 4, inf, 0, 0, 0, 5, 6, 7, nan}));
  const std::vector<uint8_t> general =
      Ros1Cloud({{"x", 4, kFloat32}, {"y", 8, kFloat32}, {"z", 12, kFloat32}}, 3, 16, 48,
                Floats({0, 1, 2, 3, 0, 0, nan, 0, 0, 5, 6, -inf}));
  for (const auto& bytes : {fast, general}) {
    absl::StatusOr<PointsMessage> m = DecodePoints(schema, bytes);
    ASSERT_THAT(m, IsOk());
    ASSERT_EQ(m->scan.points.size(), 1u);
    EXPECT_EQ(m->scan.points[0].x, 1.0f);
    EXPECT_EQ(m->scan.points[0].z, 3.0f);
  }
}

TEST(DecodeMessageTest, HostileCountsAndStringsAreRefusedWithTheirFieldAndOffset) {
  const MessageSchema tf = Builtin("tf2_msgs/TFMessage");
  Ros1Bytes b;
  b.U32(0x7fffffff).Header("odom");
  EXPECT_THAT(DecodeTransforms(tf, b.bytes),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "tf2_msgs/TFMessage: field transforms: 2147483647 elements cannot fit the bytes left at byte 4"));
  Ros1Bytes s;
  s.U32(1).U32(1).U32(2).U32(3).U32(1000).Raw("abc", 3);
  EXPECT_THAT(DecodeTransforms(tf, s.bytes),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "field transforms[0].header.frame_id: a string of 1000 bytes runs past the end at byte 20"));
  const MessageSchema custom = Builtin("livox_ros_driver2/CustomMsg");
  Ros1Bytes c;
  c.Header("f").U32(0).U32(0).U32(0).U8(1).U8(0).U8(0).U8(0).U32(0x10000000);
  EXPECT_THAT(DecodePoints(custom, c.bytes),
              StatusIs(absl::StatusCode::kInvalidArgument, "field points: 268435456 elements of 5100273664 bytes"));
}

TEST(DecodeMessageTest, CdrEncapsulationHeader) {
  const MessageSchema schema = Builtin("geometry_msgs/PoseStamped", Encoding::kCdr);
  const std::vector<uint8_t> little = LoadFixture(Encoding::kCdr, "pose_stamped", "geometry_msgs/msg/PoseStamped").bytes;
  const std::vector<uint8_t> big = FixtureBytes("ros2/pose_stamped_big_endian.bin");
  ASSERT_EQ(big[1], 0x00);  // CDR_BE
  absl::StatusOr<std::vector<StampedTransform>> a = DecodeTransforms(schema, little);
  absl::StatusOr<std::vector<StampedTransform>> b = DecodeTransforms(schema, big);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  EXPECT_EQ((*b)[0].t_ns, kStampNs);
  EXPECT_EQ((*b)[0].frame_id, "map");
  EXPECT_EQ((*b)[0].pose.position, (*a)[0].pose.position);
  EXPECT_TRUE((*b)[0].pose.orientation.coeffs() == (*a)[0].pose.orientation.coeffs());
  std::vector<uint8_t> xcdr2 = little;
  xcdr2[1] = 0x07;
  EXPECT_THAT(DecodeTransforms(schema, xcdr2), StatusIs(absl::StatusCode::kUnimplemented, "0x0007"));
  xcdr2[1] = 0x42;
  EXPECT_THAT(DecodeTransforms(schema, xcdr2), StatusIs(absl::StatusCode::kInvalidArgument, "unknown"));
  EXPECT_THAT(DecodeHeaderStampNs(schema, absl::MakeConstSpan(little.data(), 3)),
              StatusIs(absl::StatusCode::kInvalidArgument, "encapsulation header"));
  // A CDR string must end in its NUL.
  std::vector<uint8_t> no_nul = little;
  no_nul[4 + 8 + 4 + 3] = 'x';  // "map\0" after sec, nanosec and the length
  EXPECT_THAT(DecodeTransforms(schema, no_nul), StatusIs(absl::StatusCode::kInvalidArgument, "NUL"));
}

TEST(DecodeMessageTest, BoundsWstringsAndWrongKinds) {
  absl::StatusOr<MessageSchema> bounded =
      MessageSchema::Parse("p/B",
                           "std_msgs/Header header\nint16[<=2] few\nstring<=3 s\n=====\nMSG: std_msgs/Header\n"
                           "builtin_interfaces/Time stamp\nstring frame_id\n",
                           Encoding::kCdr);
  ASSERT_THAT(bounded, IsOk());
  // CDR_LE; Time (0, 0); frame_id ""; few = [1, 2, 3]; s absent.
  const std::vector<uint8_t> over = {0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0,
                                     3, 0, 0, 0, 1, 0, 2, 0, 3, 0};
  EXPECT_THAT(DecodeHeaderStampNs(*bounded, over), IsOk());  // the header alone is read
  absl::StatusOr<MessageBytes> opened = OpenMessage(*bounded, over);
  ASSERT_THAT(opened, IsOk());
  EXPECT_THAT(WalkMessage(*bounded, *opened),
              StatusIs(absl::StatusCode::kInvalidArgument, "p/B: field few: a count of 3 over the bound 2 at byte 20 of 30"));
  const MessageSchema odometry = Builtin("nav_msgs/Odometry");
  EXPECT_THAT(DecodePoints(odometry, over), StatusIs(absl::StatusCode::kInvalidArgument, "not a point cloud"));
  EXPECT_THAT(DecodeTransforms(Builtin("sensor_msgs/PointCloud2"), over),
              StatusIs(absl::StatusCode::kInvalidArgument, "not a pose"));
  absl::StatusOr<MessageSchema> wide = MessageSchema::Parse("tf2_msgs/TFMessage", "wstring w\n", Encoding::kCdr);
  ASSERT_THAT(wide, IsOk());
  EXPECT_THAT(DecodeTransforms(*wide, std::vector<uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 0}),
              StatusIs(absl::StatusCode::kUnimplemented, "wstring"));
}

// "time" as a CDR primitive (Foxglove's reading of ROS 2 definitions) is
// int32 sec + uint32 nanosec; ROS 1's is uint32 secs.
TEST(DecodeMessageTest, TimePrimitiveSignednessFollowsTheEncoding) {
  const std::string text = "Header header\n=====\nMSG: std_msgs/Header\ntime stamp\nstring frame_id\n";
  const std::vector<uint8_t> cdr = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 5, 0, 0, 0, 1, 0, 0, 0, 0};
  absl::StatusOr<MessageSchema> ros2 = MessageSchema::Parse("p/Stamped", text, Encoding::kCdr);
  ASSERT_THAT(ros2, IsOk());
  absl::StatusOr<int64_t> stamp = DecodeHeaderStampNs(*ros2, cdr);
  ASSERT_THAT(stamp, IsOk());
  EXPECT_EQ(*stamp, -1'000'000'000 + 5);
  absl::StatusOr<MessageSchema> ros1 = MessageSchema::Parse("p/Stamped", text, Encoding::kRos1);
  ASSERT_THAT(ros1, IsOk());
  stamp = DecodeHeaderStampNs(*ros1, std::vector<uint8_t>{0xff, 0xff, 0xff, 0xff, 5, 0, 0, 0, 0, 0, 0, 0});
  ASSERT_THAT(stamp, IsOk());
  EXPECT_EQ(*stamp, int64_t{0xffffffff} * 1'000'000'000 + 5);
}

TEST(DecodeMessageTest, NonUnitQuaternionIsRefusedNamingTheField) {
  const MessageSchema schema = Builtin("geometry_msgs/PoseStamped");
  Ros1Bytes b;
  b.Header("map").F64(1).F64(2).F64(3).F64(0).F64(0).F64(0).F64(0);
  EXPECT_THAT(DecodeTransforms(schema, b.bytes),
              StatusIs(absl::StatusCode::kInvalidArgument, "geometry_msgs/Pose at pose"));
}

// Three CustomPoints (offset_time 10, 20 with a NaN x, 0xffffffff) under
// three timebases: offsets kept only when all fit [stamp, stamp + 2^32 ns).
TEST(DecodeMessageTest, CustomMsgOffsetsOutOfRangeAreLeftEmpty) {
  const MessageSchema schema = Builtin("livox_ros_driver/CustomMsg");
  const int64_t stamp = 1'700'000'000'000'000'005;  // Ros1Bytes::Header
  auto message = [](int64_t timebase) {
    Ros1Bytes b;
    b.Header("f").U64(static_cast<uint64_t>(timebase)).U32(3).U8(1).U8(0).U8(0).U8(0).U32(3);
    b.U32(10).F32(1).F32(2).F32(3).U8(9).U8(0).U8(0);
    b.U32(20).F32(std::nanf("")).F32(2).F32(3).U8(9).U8(0).U8(0);
    b.U32(0xffffffff).F32(4).F32(5).F32(6).U8(7).U8(0).U8(0);
    return b.bytes;
  };
  absl::StatusOr<PointsMessage> m = DecodePoints(schema, message(stamp));
  ASSERT_THAT(m, IsOk());
  ASSERT_EQ(m->scan.points.size(), 2u);  // the NaN point dropped
  EXPECT_EQ(m->scan.points[1].x, 4.0f);
  EXPECT_EQ(m->scan.points[1].intensity, 7.0f);
  EXPECT_EQ(m->scan.time_offset_ns, (std::vector<uint32_t>{10, 0xffffffff}));
  for (const int64_t timebase : {stamp + 1, stamp - 11}) {
    m = DecodePoints(schema, message(timebase));
    ASSERT_THAT(m, IsOk());
    EXPECT_EQ(m->scan.points.size(), 2u);
    EXPECT_TRUE(m->scan.time_offset_ns.empty()) << timebase - stamp;
  }
}

TEST(MessageKindTest, NamesAndSpellings) {
  EXPECT_EQ(KindOfType("sensor_msgs/PointCloud2"), MessageKind::kPointCloud2);
  EXPECT_EQ(KindOfType("sensor_msgs/msg/PointCloud2"), MessageKind::kPointCloud2);
  EXPECT_EQ(KindOfType("livox_ros_driver/CustomMsg"), MessageKind::kLivoxCustomMsg);
  EXPECT_EQ(KindOfType("livox_ros_driver2/msg/CustomMsg"), MessageKind::kLivoxCustomMsg);
  EXPECT_EQ(KindOfType("nav_msgs/msg/Odometry"), MessageKind::kOdometry);
  EXPECT_EQ(KindOfType("geometry_msgs/PoseStamped"), MessageKind::kPoseStamped);
  EXPECT_EQ(KindOfType("geometry_msgs/msg/PoseWithCovarianceStamped"), MessageKind::kPoseWithCovarianceStamped);
  EXPECT_EQ(KindOfType("geometry_msgs/TransformStamped"), MessageKind::kTransformStamped);
  EXPECT_EQ(KindOfType("tf/tfMessage"), MessageKind::kTfMessage);
  EXPECT_EQ(KindOfType("tf2_msgs/msg/TFMessage"), MessageKind::kTfMessage);
  EXPECT_EQ(KindOfType("sensor_msgs/Imu"), MessageKind::kOther);
  EXPECT_EQ(KindOfType("PointCloud2"), MessageKind::kOther);
  EXPECT_EQ(KindName(MessageKind::kPointCloud2), "points (PointCloud2)");
  EXPECT_EQ(KindName(MessageKind::kOdometry), "pose (Odometry)");
  EXPECT_EQ(KindName(MessageKind::kOther), "other");
  EXPECT_TRUE(IsPointsKind(MessageKind::kLivoxCustomMsg));
  EXPECT_FALSE(IsPointsKind(MessageKind::kTfMessage));
  EXPECT_TRUE(IsPoseKind(MessageKind::kTfMessage));
  EXPECT_FALSE(IsPoseKind(MessageKind::kOther));
  EXPECT_FALSE(IsPoseKind(MessageKind::kPointCloud2));
}

INSTANTIATE_TEST_SUITE_P(Encodings, DecodeTest, ::testing::Values(Encoding::kRos1, Encoding::kCdr),
                         [](const ::testing::TestParamInfo<Encoding>& info) {
                           return info.param == Encoding::kRos1 ? "Ros1" : "Cdr";
                         });

}  // namespace
}  // namespace uavtrack::rosmsg
