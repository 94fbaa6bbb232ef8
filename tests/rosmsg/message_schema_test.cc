// MessageSchema::Parse on the definitions recordings store (genpy's
// _full_text for ROS 1, the ros2msg form for ROS 2: tests/fixtures/rosmsg),
// on the built-in definitions, on the syntax corners of the .msg format, and
// on malformed definitions; and the fixed-size element layouts of
// message_reader.h.
#include "lib/rosmsg/message_schema.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/rosmsg/builtin_definitions.h"
#include "lib/rosmsg/message_reader.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::rosmsg {
namespace {

using ::testing::ElementsAre;
using testing_util::StatusIs;

// A definition text of tests/fixtures/rosmsg (from the source tree ctest
// names in UAVTRACK_SOURCE_DIR, else the working directory).
std::string SchemaFixture(const std::string& relative) {
  const char* root = std::getenv("UAVTRACK_SOURCE_DIR");
  const std::string path = std::string(root != nullptr ? root : ".") + "/tests/fixtures/rosmsg/" + relative;
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> FieldNames(const MessageDefinition& message) {
  std::vector<std::string> names;
  for (const FieldSchema& field : message.fields) names.push_back(field.name);
  return names;
}

const MessageDefinition& Nested(const MessageSchema& schema, const MessageDefinition& message,
                                const std::string& field) {
  for (const FieldSchema& f : message.fields) {
    if (f.name == field && f.type == FieldType::kMessage) return schema.message(f.message);
  }
  ADD_FAILURE() << message.type << " has no message field " << field;
  return message;
}

// The same layout, field by field and type by type, down every nested type.
void ExpectSameLayout(const MessageSchema& a, int ia, const MessageSchema& b, int ib) {
  const MessageDefinition& ma = a.message(ia);
  const MessageDefinition& mb = b.message(ib);
  EXPECT_EQ(ma.type, mb.type);
  ASSERT_EQ(FieldNames(ma), FieldNames(mb)) << ma.type;
  for (size_t i = 0; i < ma.fields.size(); ++i) {
    const FieldSchema& fa = ma.fields[i];
    const FieldSchema& fb = mb.fields[i];
    EXPECT_EQ(fa.type, fb.type) << ma.type << "." << fa.name;
    EXPECT_EQ(fa.array, fb.array) << ma.type << "." << fa.name;
    EXPECT_EQ(fa.fixed_length, fb.fixed_length) << ma.type << "." << fa.name;
    if (fa.type == FieldType::kMessage && fb.type == FieldType::kMessage) {
      ExpectSameLayout(a, fa.message, b, fb.message);
    }
  }
}

TEST(MessageSchemaTest, ParsesGenpyFullTextOfPointCloud2) {
  absl::StatusOr<MessageSchema> schema =
      MessageSchema::Parse("sensor_msgs/PointCloud2", SchemaFixture("ros1/cloud_xyzi_offset_time.msg"), Encoding::kRos1);
  ASSERT_TRUE(schema.ok()) << schema.status();
  EXPECT_EQ(schema->type(), "sensor_msgs/PointCloud2");
  EXPECT_EQ(schema->encoding(), Encoding::kRos1);
  EXPECT_THAT(FieldNames(schema->root()), ElementsAre("header", "height", "width", "fields", "is_bigendian",
                                                      "point_step", "row_step", "data", "is_dense"));
  const MessageDefinition& header = Nested(*schema, schema->root(), "header");
  EXPECT_EQ(header.type, "std_msgs/Header");
  EXPECT_THAT(FieldNames(header), ElementsAre("seq", "stamp", "frame_id"));
  EXPECT_EQ(header.fields[1].type, FieldType::kTime);
  // PointField's eight constants are skipped.
  EXPECT_THAT(FieldNames(Nested(*schema, schema->root(), "fields")), ElementsAre("name", "offset", "datatype", "count"));
  const FieldSchema& data = schema->root().fields[7];
  EXPECT_EQ(data.type, FieldType::kUint8);
  EXPECT_EQ(data.array, ArrayKind::kSequence);
}

TEST(MessageSchemaTest, ParsesRos2msgFormWithBuiltinInterfacesTime) {
  absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(
      "sensor_msgs/msg/PointCloud2", SchemaFixture("ros2/cloud_xyzi_offset_time.msg"), Encoding::kCdr);
  ASSERT_TRUE(schema.ok()) << schema.status();
  EXPECT_EQ(schema->type(), "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(schema->root().type, "sensor_msgs/PointCloud2");
  const MessageDefinition& header = Nested(*schema, schema->root(), "header");
  EXPECT_THAT(FieldNames(header), ElementsAre("stamp", "frame_id"));
  const MessageDefinition& time = Nested(*schema, header, "stamp");
  EXPECT_EQ(time.type, "builtin_interfaces/Time");
  EXPECT_THAT(FieldNames(time), ElementsAre("sec", "nanosec"));
  EXPECT_EQ(time.fields[0].type, FieldType::kInt32);
  EXPECT_EQ(time.fields[1].type, FieldType::kUint32);
}

// Every fixture's definition parses, and the built-in definition of its type
// has the same layout.
TEST(MessageSchemaTest, BuiltinDefinitionsMatchTheStoredOnes) {
  const std::vector<std::pair<std::string, std::string>> fixtures = {
      {"cloud_xyzrtlt", "sensor_msgs/PointCloud2"},   {"odometry", "nav_msgs/Odometry"},
      {"pose_stamped", "geometry_msgs/PoseStamped"},  {"pose_with_covariance_stamped", "geometry_msgs/PoseWithCovarianceStamped"},
      {"tf_message", "tf2_msgs/TFMessage"},           {"transform_stamped", "geometry_msgs/TransformStamped"},
      {"custom_livox2", "livox_ros_driver2/CustomMsg"},
  };
  for (const auto& [name, type] : fixtures) {
    for (const auto& [dir, encoding] : {std::pair{"ros1/", Encoding::kRos1}, {"ros2/", Encoding::kCdr}}) {
      SCOPED_TRACE(dir + name);
      absl::StatusOr<MessageSchema> stored = MessageSchema::Parse(type, SchemaFixture(dir + name + ".msg"), encoding);
      absl::StatusOr<MessageSchema> builtin = MessageSchema::Parse(type, "", encoding);
      ASSERT_TRUE(stored.ok()) << stored.status();
      ASSERT_TRUE(builtin.ok()) << builtin.status();
      ExpectSameLayout(*stored, 0, *builtin, 0);
    }
  }
  absl::StatusOr<MessageSchema> livox1 =
      MessageSchema::Parse("livox_ros_driver/CustomMsg", SchemaFixture("ros1/custom_livox1.msg"), Encoding::kRos1);
  ASSERT_TRUE(livox1.ok()) << livox1.status();
  ExpectSameLayout(*livox1, 0, *MessageSchema::Parse("livox_ros_driver/CustomMsg", "", Encoding::kRos1), 0);
}

TEST(MessageSchemaTest, BuiltinHeaderDiffersBetweenRos1AndRos2) {
  absl::StatusOr<MessageSchema> ros1 = MessageSchema::Parse("std_msgs/Header", "", Encoding::kRos1);
  absl::StatusOr<MessageSchema> ros2 = MessageSchema::Parse("std_msgs/msg/Header", "", Encoding::kCdr);
  ASSERT_TRUE(ros1.ok() && ros2.ok());
  EXPECT_THAT(FieldNames(ros1->root()), ElementsAre("seq", "stamp", "frame_id"));
  EXPECT_THAT(FieldNames(ros2->root()), ElementsAre("stamp", "frame_id"));
  EXPECT_TRUE(MessageSchema::Parse("tf/tfMessage", "", Encoding::kRos1).ok());
  EXPECT_THAT(MessageSchema::Parse("tf/tfMessage", "", Encoding::kCdr), StatusIs(absl::StatusCode::kNotFound, "tf/tfMessage"));
  EXPECT_THAT(MessageSchema::Parse("sensor_msgs/Image", "", Encoding::kRos1),
              StatusIs(absl::StatusCode::kNotFound, "sensor_msgs/Image"));
  EXPECT_FALSE(BuiltinDefinition("sensor_msgs/Imu", Encoding::kCdr).has_value());
}

TEST(MessageSchemaTest, ReadsTheSyntaxCornersOfMsgFiles) {
  const std::string text =
      "# a comment line\n"
      "int32 A_CONSTANT=5\n"
      "string S_CONSTANT = has # and = inside\n"
      "  float64 with_default 1.5   # ROS 2 default value\n"
      "string<=8 bounded_string \"x # y\"\n"
      "int16[<=4] bounded_sequence [1, 2]\n"
      "uint8[3] fixed\n"
      "string<=5[<=10] bounded_strings\n"
      "byte b\nchar c\nduration d\nwstring w\n"
      "Inner[] relative\n"
      "other_pkg/msg/Outer spelled_ros2\n"
      "================================================================================\n"
      "MSG: test_pkg/Inner\n"
      "\n"
      "================================================================================\n"
      "MSG: other_pkg/Outer\n"
      "bool flag\n";
  absl::StatusOr<MessageSchema> ros2 = MessageSchema::Parse("test_pkg/Corners", text, Encoding::kCdr);
  ASSERT_TRUE(ros2.ok()) << ros2.status();
  const MessageDefinition& root = ros2->root();
  EXPECT_THAT(FieldNames(root), ElementsAre("with_default", "bounded_string", "bounded_sequence", "fixed",
                                            "bounded_strings", "b", "c", "d", "w", "relative", "spelled_ros2"));
  const FieldSchema& strings = root.fields[4];
  EXPECT_EQ(strings.type, FieldType::kString);
  EXPECT_EQ(strings.string_bound, 5u);
  EXPECT_EQ(strings.sequence_bound, 10u);
  EXPECT_EQ(root.fields[1].string_bound, 8u);
  EXPECT_EQ(root.fields[2].sequence_bound, 4u);
  EXPECT_EQ(root.fields[2].type, FieldType::kInt16);
  EXPECT_EQ(root.fields[3].array, ArrayKind::kFixed);
  EXPECT_EQ(root.fields[3].fixed_length, 3u);
  EXPECT_EQ(root.fields[5].type, FieldType::kUint8);  // ROS 2 byte is an octet
  EXPECT_EQ(root.fields[7].type, FieldType::kDuration);
  EXPECT_EQ(root.fields[8].type, FieldType::kWstring);
  EXPECT_EQ(ros2->message(root.fields[9].message).type, "test_pkg/Inner");
  EXPECT_EQ(ros2->message(root.fields[10].message).type, "other_pkg/Outer");
  // An empty ROS 2 message has one uint8 member (ROS 2 design "Legacy
  // interface definition"); in ROS 1 it has none.
  EXPECT_THAT(FieldNames(ros2->message(root.fields[9].message)), ElementsAre("structure_needs_at_least_one_member"));
  absl::StatusOr<MessageSchema> ros1 = MessageSchema::Parse("test_pkg/Corners", text, Encoding::kRos1);
  ASSERT_TRUE(ros1.ok()) << ros1.status();
  EXPECT_EQ(ros1->root().fields[5].type, FieldType::kInt8);  // ROS 1 byte is a deprecated int8
  EXPECT_TRUE(ros1->message(ros1->root().fields[9].message).fields.empty());
}

TEST(MessageSchemaTest, RefusesMalformedDefinitions) {
  using absl::StatusCode;
  const Encoding ros1 = Encoding::kRos1;
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint8 ok\nfloat32\n", ros1), StatusIs(StatusCode::kInvalidArgument, "line 2"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint8[x] bad\n", ros1), StatusIs(StatusCode::kInvalidArgument, "array length"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint8 9lives\n", ros1), StatusIs(StatusCode::kInvalidArgument, "field name"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "int32<=5 n\n", ros1), StatusIs(StatusCode::kInvalidArgument, "non-string"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint8 a\n=====\nuint8 b\n", ros1),
              StatusIs(StatusCode::kInvalidArgument, "MSG:"));
  EXPECT_THAT(MessageSchema::Parse("NoPackage", "uint8 a\n", ros1), StatusIs(StatusCode::kInvalidArgument, "pkg/Name"));
  // An unknown type and a dependency the text lacks: NotFound naming both.
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint8 a\nfloat128 b\n", ros1),
              StatusIs(StatusCode::kNotFound, "p/float128 (field b)"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "Header header\nuint8 a\n", ros1),
              StatusIs(StatusCode::kNotFound, "std_msgs/Header (field header)"));
  std::string odometry = SchemaFixture("ros1/odometry.msg");
  odometry.resize(odometry.find("MSG: geometry_msgs/Quaternion"));
  EXPECT_THAT(MessageSchema::Parse("nav_msgs/Odometry", odometry, ros1),
              StatusIs(StatusCode::kNotFound, "geometry_msgs/Quaternion"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "U u\n=====\nMSG: p/U\nT back\n", ros1),
              StatusIs(StatusCode::kInvalidArgument, "contains itself"));
  EXPECT_THAT(MessageSchema::Parse("p/T", "uint64[1000000000] a\n", ros1),
              StatusIs(StatusCode::kInvalidArgument, "larger than 4 GiB"));
}

TEST(MessageSchemaTest, MissingBuiltinInterfacesTimeFallsBackInRos2Only) {
  const std::string text = "builtin_interfaces/Time stamp\nstring frame_id\n";
  absl::StatusOr<MessageSchema> ros2 = MessageSchema::Parse("std_msgs/Header", text, Encoding::kCdr);
  ASSERT_TRUE(ros2.ok()) << ros2.status();
  EXPECT_THAT(FieldNames(ros2->message(ros2->root().fields[0].message)), ElementsAre("sec", "nanosec"));
  EXPECT_THAT(MessageSchema::Parse("std_msgs/Header", text, Encoding::kRos1),
              StatusIs(absl::StatusCode::kNotFound, "builtin_interfaces/Time"));
}

// livox CustomPoint: 19 packed bytes in ROS 1; in CDR the uint32 leads, so
// an element starts 4-aligned and the next one 20 bytes on.
TEST(MessageSchemaTest, CustomPointLayouts) {
  for (const Encoding encoding : {Encoding::kRos1, Encoding::kCdr}) {
    absl::StatusOr<MessageSchema> schema = MessageSchema::Parse("livox_ros_driver2/CustomPoint", "", encoding);
    ASSERT_TRUE(schema.ok()) << schema.status();
    EXPECT_TRUE(schema->root().fixed_size);
    EXPECT_EQ(schema->root().ros1_size, 19u);
    for (uint32_t phase : {0u, 4u}) {
      const FixedLayout layout = LayoutFixedMessage(*schema, 0, phase);
      EXPECT_THAT(layout.field_offsets, ElementsAre(0, 4, 8, 12, 16, 17, 18));
      EXPECT_EQ(layout.extent, 19u);
      EXPECT_EQ(layout.stride, encoding == Encoding::kCdr ? 20u : 19u);
    }
    EXPECT_EQ(FirstAlignment(*schema, 0), encoding == Encoding::kCdr ? 4u : 1u);
  }
}

// {uint8; float64; uint32; float32 x3; uint8}: the float64's padding
// depends on the element's start modulo 8.
TEST(MessageSchemaTest, CdrLayoutDependsOnStartPhase) {
  absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(
      "p/P", "uint8 line\nfloat64 weight\nuint32 t\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 r\n", Encoding::kCdr);
  ASSERT_TRUE(schema.ok()) << schema.status();
  const FixedLayout at0 = LayoutFixedMessage(*schema, 0, 0);
  EXPECT_THAT(at0.field_offsets, ElementsAre(0, 8, 16, 20, 24, 28, 32));
  EXPECT_EQ(at0.extent, 33u);
  EXPECT_EQ(at0.stride, 33u);
  const FixedLayout at1 = LayoutFixedMessage(*schema, 0, 1);  // weight at absolute 8: 7 bytes on
  EXPECT_THAT(at1.field_offsets, ElementsAre(0, 7, 15, 19, 23, 27, 31));
  EXPECT_EQ(at1.extent, 32u);
  const FixedLayout ros1 = LayoutFixedMessage(*MessageSchema::Parse("p/P", "uint8 line\nfloat64 weight\n", Encoding::kRos1), 0, 3);
  EXPECT_THAT(ros1.field_offsets, ElementsAre(0, 1));
  EXPECT_EQ(ros1.stride, 9u);
}

// An array of fixed-size elements whose CDR padding varies by start phase,
// after 0-7 bytes of padding and with 0-40 elements: the walk accepts
// exactly the bytes an element-by-element layout gives (it skips whole
// cycles of phases; this counts them one by one).
TEST(MessageSchemaTest, CdrFixedArrayExtentMatchesElementByElementLayout) {
  absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(
      "p/A", "uint8[] pad\nP[] items\n=====\nMSG: p/P\nuint8 line\nfloat64 weight\nuint32 t\nuint8 r\n",
      Encoding::kCdr);
  ASSERT_TRUE(schema.ok()) << schema.status();
  const int element = schema->root().fields[1].message;
  for (uint32_t pad = 0; pad < 8; ++pad) {
    for (uint32_t count = 0; count <= 40; ++count) {
      // Body: pad count, pad bytes, items count (4-aligned), the elements.
      uint64_t end = 4 + pad;
      end += (4 - end % 4) % 4 + 4;
      for (uint32_t i = 0; i < count; ++i) {
        const FixedLayout layout = LayoutFixedMessage(*schema, element, static_cast<uint32_t>(end % 8));
        end += i + 1 == count ? layout.extent : layout.stride;
      }
      std::vector<uint8_t> bytes(4 + end, 0);
      bytes[1] = 1;  // CDR_LE
      bytes[4] = static_cast<uint8_t>(pad);
      const size_t items_at = 4 + ((4 + pad + 3) / 4) * 4;
      bytes[items_at] = static_cast<uint8_t>(count);
      absl::StatusOr<MessageBytes> whole = OpenMessage(*schema, bytes);
      ASSERT_TRUE(whole.ok());
      EXPECT_TRUE(WalkMessage(*schema, *whole).ok()) << pad << " " << count;
      bytes.pop_back();
      absl::StatusOr<MessageBytes> cut = OpenMessage(*schema, bytes);
      ASSERT_TRUE(cut.ok());
      EXPECT_FALSE(WalkMessage(*schema, *cut).ok()) << pad << " " << count;
    }
  }
}

}  // namespace
}  // namespace uavtrack::rosmsg
