#include "lib/viz/scene_messages.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/viz/descriptor_set.h"
#include "tests/testing/eigen_expect.h"

namespace uavtrack::viz {
namespace {

using ::testing::ElementsAre;
using testing_util::ExpectVectorNear;

Eigen::Vector3d AsVector(const foxglove::Vector3& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d PositionOf(const foxglove::Pose& pose) { return AsVector(pose.position()); }
Eigen::Quaterniond OrientationOf(const foxglove::Pose& pose) {
  return Eigen::Quaterniond(pose.orientation().w(), pose.orientation().x(), pose.orientation().y(),
                            pose.orientation().z());
}
std::string MetadataValue(const foxglove::SceneEntity& entity, const std::string& key) {
  for (const foxglove::KeyValuePair& kv : entity.metadata()) {
    if (kv.key() == key) return kv.value();
  }
  return "<none>";
}

// The schema data is a FileDescriptorSet from which a pool of its own
// (no generated code) decodes a message that the generated code wrote.
TEST(DescriptorSetTest, HoldsEveryImportBeforeItsUserAndDecodesTheMessage) {
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(SerializedFileDescriptorSet(*foxglove::SceneUpdate::descriptor())));
  std::vector<std::string> names;
  google::protobuf::DescriptorPool pool;
  for (const google::protobuf::FileDescriptorProto& file : set.file()) {
    names.push_back(file.name());
    // BuildFile fails when an import is not in the pool yet: the order is checked here.
    ASSERT_NE(pool.BuildFile(file), nullptr) << file.name();
  }
  EXPECT_EQ(names.back(), "foxglove/SceneUpdate.proto");
  EXPECT_THAT(names, ::testing::Contains("google/protobuf/timestamp.proto"));
  EXPECT_THAT(names, ::testing::Contains("foxglove/SpherePrimitive.proto"));
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());

  const google::protobuf::Descriptor* type = pool.FindMessageTypeByName("foxglove.SceneUpdate");
  ASSERT_NE(type, nullptr);
  TrackEstimate track;
  track.track_id = 42;
  const foxglove::SceneUpdate update = TrackSceneOf(5, {track}, {7});
  google::protobuf::DynamicMessageFactory factory(&pool);
  std::unique_ptr<google::protobuf::Message> decoded(factory.GetPrototype(type)->New());
  ASSERT_TRUE(decoded->ParseFromString(update.SerializeAsString()));
  EXPECT_EQ(decoded->DebugString(), update.DebugString());
}

TEST(SceneMessagesTest, EllipsoidAxesAndDiametersRebuildTheCovariance) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3d covariance = rotation * Eigen::Vector3d(4.0, 1.0, 0.25).asDiagonal() * rotation.transpose();
  const Ellipsoid e = ThreeSigmaEllipsoid(covariance);
  std::vector<double> diameters = {e.diameters.x(), e.diameters.y(), e.diameters.z()};
  std::sort(diameters.begin(), diameters.end());
  EXPECT_NEAR(diameters[0], 2 * 3 * 0.5, 1e-9);
  EXPECT_NEAR(diameters[1], 2 * 3 * 1.0, 1e-9);
  EXPECT_NEAR(diameters[2], 2 * 3 * 2.0, 1e-9);
  const Eigen::Matrix3d axes = e.orientation.toRotationMatrix();
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
  const Eigen::Vector3d sigmas = e.diameters / 6.0;
  const Eigen::Matrix3d rebuilt = axes * sigmas.cwiseAbs2().asDiagonal() * axes.transpose();
  EXPECT_LE((rebuilt - covariance).norm(), 1e-9);
}

TEST(SceneMessagesTest, PointCloudPacksFiniteFloat32PointsInTheSensorFrame) {
  Scan scan;
  scan.t_ns = 3'000'000'007;
  scan.sensor_id = "left";
  scan.points = {{1.5f, -2.0f, 3.25f, 17.0f},
                 {std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f, 0.0f},
                 {-0.5f, 0.0f, 8.0f, 255.0f}};
  const foxglove::PointCloud cloud = PointCloudOf(scan);
  EXPECT_EQ(cloud.frame_id(), "left");
  EXPECT_EQ(cloud.timestamp().seconds(), 3);
  EXPECT_EQ(cloud.timestamp().nanos(), 7);
  EXPECT_EQ(cloud.point_stride(), 16u);
  ASSERT_EQ(cloud.fields_size(), 4);
  EXPECT_EQ(cloud.fields(3).name(), "intensity");
  EXPECT_EQ(cloud.fields(3).offset(), 12u);
  EXPECT_EQ(cloud.fields(3).type(), foxglove::PackedElementField::FLOAT32);
  ASSERT_EQ(cloud.data().size(), 2u * 16u);
  std::vector<float> values(8);
  std::memcpy(values.data(), cloud.data().data(), 32);  // little-endian host, as the test machines are
  EXPECT_THAT(values, ElementsAre(1.5f, -2.0f, 3.25f, 17.0f, -0.5f, 0.0f, 8.0f, 255.0f));
  EXPECT_EQ(PointCloudOf(Scan()).frame_id(), "sensor");
}

TEST(SceneMessagesTest, TransformIsTheEgoPoseFromWorldToSensor) {
  Pose pose;
  pose.position = {1.0, 2.0, 3.0};
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const foxglove::FrameTransform tf = SensorTransformOf(10, "", pose);
  EXPECT_EQ(tf.parent_frame_id(), "world");
  EXPECT_EQ(tf.child_frame_id(), "sensor");
  ExpectVectorNear(AsVector(tf.translation()), pose.position);
  EXPECT_NEAR(tf.rotation().w(), pose.orientation.w(), 1e-15);
  EXPECT_NEAR(tf.rotation().z(), pose.orientation.z(), 1e-15);
}

TEST(SceneMessagesTest, TrackEntityCarriesIdStatusEllipsoidArrowAndMetadata) {
  TrackEstimate track;
  track.track_id = 12;
  track.status = TrackStatus::kConfirmed;
  track.t_ns = 2'500'000'000;
  track.position = {10.0, -4.0, 20.0};
  track.velocity = {0.0, 3.0, 0.0};
  track.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(1.0, 4.0, 0.01).asDiagonal();
  track.hits = 9;
  const foxglove::SceneEntity e = TrackEntityOf(track);
  EXPECT_EQ(e.id(), "12");
  EXPECT_EQ(e.frame_id(), "world");
  EXPECT_EQ(e.timestamp().seconds(), 2);
  EXPECT_EQ(e.timestamp().nanos(), 500'000'000);
  ASSERT_EQ(e.spheres_size(), 1);
  ExpectVectorNear(PositionOf(e.spheres(0).pose()), track.position);
  // Diameters 6 sigma along the principal axes: world x 6 m, y 12 m, z 0.6 m.
  const Eigen::Vector3d size = AsVector(e.spheres(0).size());
  const Eigen::Matrix3d axes = OrientationOf(e.spheres(0).pose()).toRotationMatrix();
  const Eigen::Vector3d world_extent = (axes * size.asDiagonal()).cwiseAbs().rowwise().sum();
  ExpectVectorNear(world_extent, Eigen::Vector3d(6.0, 12.0, 0.6), 1e-9);
  EXPECT_EQ(e.spheres(0).color().g(), StatusColor(TrackStatus::kConfirmed).g());
  ASSERT_EQ(e.arrows_size(), 1);
  ExpectVectorNear(OrientationOf(e.arrows(0).pose()) * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-12);
  EXPECT_NEAR(e.arrows(0).shaft_length() + e.arrows(0).head_length(), 3.0, 1e-12);
  ASSERT_EQ(e.texts_size(), 1);
  EXPECT_EQ(e.texts(0).text(), "12 confirmed");
  EXPECT_EQ(MetadataValue(e, "status"), "confirmed");
  EXPECT_EQ(MetadataValue(e, "velocity_mps"), "0.000 3.000 0.000");
  EXPECT_EQ(MetadataValue(e, "hits"), "9");
  EXPECT_EQ(MetadataValue(e, "model_probabilities"), "<none>");  // unknown: all zero
  EXPECT_NE(StatusColor(TrackStatus::kTentative).r(), StatusColor(TrackStatus::kConfirmed).r());
  EXPECT_NE(StatusColor(TrackStatus::kDormant).g(), StatusColor(TrackStatus::kConfirmed).g());
}

TEST(SceneMessagesTest, DetectionsAreCubesOfOneEntityPerSensor) {
  PerceptionFrame frame;
  frame.t_ns = 100;
  frame.sensor_id = "right";
  Detection d;
  d.position_global = {5.0, 6.0, 7.0};
  d.extent = {0.5, 0.05, 0.3};
  frame.detections = {d, d};
  const foxglove::SceneUpdate update = DetectionSceneOf(frame);
  ASSERT_EQ(update.entities_size(), 1);
  EXPECT_EQ(update.entities(0).id(), "detections/right");
  ASSERT_EQ(update.entities(0).cubes_size(), 2);
  ExpectVectorNear(PositionOf(update.entities(0).cubes(0).pose()), d.position_global);
  ExpectVectorNear(AsVector(update.entities(0).cubes(0).size()), Eigen::Vector3d(0.5, 0.2, 0.3));
  frame.detections.clear();
  EXPECT_EQ(DetectionSceneOf(frame).entities(0).cubes_size(), 0);  // clears the sensor's last cubes
}

TEST(SceneMessagesTest, EndedTracksAreDeletedByIdAtTheUpdateTime) {
  const foxglove::SceneUpdate update = TrackSceneOf(1'000'000'000, {}, {3, 8});
  ASSERT_EQ(update.deletions_size(), 2);
  EXPECT_EQ(update.deletions(0).id(), "3");
  EXPECT_EQ(update.deletions(1).id(), "8");
  EXPECT_EQ(update.deletions(1).type(), foxglove::SceneEntityDeletion::MATCHING_ID);
  EXPECT_EQ(update.deletions(1).timestamp().seconds(), 1);
  EXPECT_EQ(update.entities_size(), 0);
}

}  // namespace
}  // namespace uavtrack::viz
