#include "lib/config/detector_config.h"

#include <cstdio>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/temp_dir.h"

namespace uavtrack::config {
namespace {

using ::testing::HasSubstr;
using testing_util::WriteTempFile;

struct PaperRow {
  const char* name;
  double eps0;
  int min_pts;
  double voxel;
  bool layer3;
};

TEST(DetectorPresetTest, TablesOneAndTwoAsThePaperPrintsThem) {
  const PaperRow rows[] = {
      {"O", 0.60, 2, 0.05, false},  {"A", 0.45, 3, 0.04, false}, {"B", 0.70, 2, 0.06, false},
      {"C", 0.60, 2, 0.04, false},  {"D", 0.55, 2, 0.05, false}, {"S1", 0.80, 1, 0.06, true},
      {"S4", 0.50, 4, 0.04, true},  {"MR", 0.80, 2, 0.07, true}, {"A_s", 0.50, 3, 0.05, false},
      {"B_s", 0.40, 2, 0.05, false}, {"C_s", 0.45, 3, 0.05, false}};
  // The paper's presets first, in the paper's order, then ours.
  ASSERT_EQ(DetectorPresetNames().size(), std::size(rows) + 2);
  for (size_t i = 0; i < std::size(rows); ++i) EXPECT_EQ(DetectorPresetNames()[i], rows[i].name);
  for (const PaperRow& row : rows) {
    auto c = DetectorPreset(row.name);
    ASSERT_TRUE(c.ok()) << row.name;
    EXPECT_DOUBLE_EQ(c->clustering().eps0(), row.eps0) << row.name;
    EXPECT_EQ(c->clustering().min_pts(), row.min_pts) << row.name;
    EXPECT_DOUBLE_EQ(c->clustering().voxel_size(), row.voxel) << row.name;
    EXPECT_DOUBLE_EQ(c->clustering().r_ref(), 10.0) << row.name;
    EXPECT_EQ(c->consistency().enabled(), row.layer3) << row.name;
    const bool adaptive = std::string(row.name) == "C" || std::string(row.name) == "D";
    EXPECT_EQ(c->clustering().alpha() > 0.0, adaptive) << row.name;
    EXPECT_TRUE(ValidateDetectorConfig(*c).ok()) << row.name;
  }
  EXPECT_FALSE(DetectorPreset("B")->geometry().enabled());
  EXPECT_TRUE(DetectorPreset("MR")->geometry().enabled());
}

// The paper's presets keep the detector of the paper (and Tables I and III
// as they were): none of them learns a static-scene model.
TEST(DetectorPresetTest, ThePapersPresetsHaveNoStaticSceneModel) {
  for (const std::string& name : DetectorPresetNames()) {
    if (name == "SM" || name == "SM_L3") continue;
    auto c = ResolveDetectorConfig(DetectorPreset(name).value());
    ASSERT_TRUE(c.ok()) << name;
    EXPECT_FALSE(c->static_map().enabled()) << name;
    EXPECT_EQ(c->roi().r_max(), 30.0) << name;
    EXPECT_EQ(c->roi().h_min(), -10.0) << name;
  }
}

TEST(DetectorPresetTest, TheSparseRegimePresets) {
  EXPECT_EQ(std::string(kDefaultPreset), "SM");
  for (const char* name : {"SM", "SM_L3"}) {
    auto c = ResolveDetectorConfig(DetectorPreset(name).value());
    ASSERT_TRUE(c.ok()) << name;
    EXPECT_TRUE(c->static_map().enabled()) << name;
    EXPECT_EQ(c->clustering().min_pts(), 1) << name;  // a single return is a cluster
    EXPECT_EQ(c->roi().r_max(), 40.0) << name;
    EXPECT_LT(c->roi().h_min(), -100.0) << name;      // the map knows the ground
    EXPECT_FALSE(c->jump().enabled()) << name;
    // Foreign returns judged by their spread, not their count.
    EXPECT_EQ(c->geometry().clearance(), 4.0) << name;
    EXPECT_EQ(c->geometry().foreign_extent(), 1.0) << name;
    EXPECT_EQ(c->geometry().max_foreign(), 1 << 30) << name;
  }
  for (const char* name : {"O", "A", "B", "C", "D", "S1", "MR", "A_s", "B_s", "C_s"}) {
    EXPECT_EQ(DetectorPreset(name)->geometry().foreign_extent(), 0.0) << name;  // the paper's presets as they were
  }
  EXPECT_FALSE(DetectorPreset("SM")->consistency().enabled());
  EXPECT_TRUE(DetectorPreset("SM_L3")->consistency().enabled());
  EXPECT_EQ(DetectorPreset("SM_L3")->consistency().m(), 1);
}

TEST(DetectorPresetTest, UnknownPresetListsTheKnownOnes) {
  auto c = DetectorPreset("XL");
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("preset"));
  EXPECT_THAT(c.status().message(), HasSubstr("MR"));
}

TEST(ValidateDetectorConfigTest, DefaultsAreValid) {
  EXPECT_TRUE(ValidateDetectorConfig(DetectorConfig()).ok());
}

TEST(ValidateDetectorConfigTest, OutOfRangeValuesNameTheirField) {
  struct Case {
    std::string text_field;
    void (*mutate)(DetectorConfig*);
  };
  const Case cases[] = {
      {"clustering.voxel_size", [](DetectorConfig* c) { c->mutable_clustering()->set_voxel_size(0); }},
      {"clustering.voxel_size", [](DetectorConfig* c) { c->mutable_clustering()->set_voxel_size(-0.05); }},
      {"clustering.eps0", [](DetectorConfig* c) { c->mutable_clustering()->set_eps0(std::nan("")); }},
      {"clustering.alpha", [](DetectorConfig* c) { c->mutable_clustering()->set_alpha(-1); }},
      {"clustering.min_pts", [](DetectorConfig* c) { c->mutable_clustering()->set_min_pts(0); }},
      {"roi.r_max", [](DetectorConfig* c) { c->mutable_roi()->set_r_max(-3); }},
      {"roi.r_excl", [](DetectorConfig* c) { c->mutable_roi()->set_r_excl(-0.1); }},
      {"roi.h_min", [](DetectorConfig* c) { c->mutable_roi()->set_h_min(INFINITY); }},
      {"geometry.n_max", [](DetectorConfig* c) { c->mutable_geometry()->set_n_min(5); c->mutable_geometry()->set_n_max(4); }},
      {"geometry.e_max", [](DetectorConfig* c) { c->mutable_geometry()->set_e_max(0); }},
      {"jump.v_max", [](DetectorConfig* c) { c->mutable_jump()->set_v_max(-1); }},
      {"consistency.m", [](DetectorConfig* c) { c->mutable_consistency()->set_m(6); c->mutable_consistency()->set_k(5); }},
      {"consistency.t_cons", [](DetectorConfig* c) { c->mutable_consistency()->set_t_cons(0); }},
      {"max_points", [](DetectorConfig* c) { c->set_max_points(0); }},
  };
  for (const Case& test : cases) {
    DetectorConfig c;
    test.mutate(&c);
    const absl::Status s = ValidateDetectorConfig(c);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << test.text_field;
    EXPECT_THAT(s.message(), HasSubstr(test.text_field));
  }
}

TEST(ResolveDetectorConfigTest, SetFieldsOverrideThePreset) {
  DetectorConfig overrides;
  overrides.set_preset("S1");
  overrides.mutable_clustering()->set_eps0(0.7);
  overrides.mutable_consistency()->set_enabled(false);
  auto c = ResolveDetectorConfig(overrides);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_DOUBLE_EQ(c->clustering().eps0(), 0.7);           // overridden
  EXPECT_EQ(c->clustering().min_pts(), 1);                 // from S1
  EXPECT_DOUBLE_EQ(c->clustering().voxel_size(), 0.06);    // from S1
  EXPECT_FALSE(c->consistency().enabled());                // overridden to false
}

TEST(LoadDetectorConfigTest, ReadsTextFormat) {
  const std::string path = WriteTempFile("mr.txtpb",
                                     "# Max Recall, a little wider\n"
                                     "preset: \"MR\"\n"
                                     "clustering { eps0: 0.9 eps_mode: EPS_PER_POINT_RANGE }\n"
                                     "roi { h_min: -12 }\n");
  auto c = LoadDetectorConfig(path);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_DOUBLE_EQ(c->clustering().eps0(), 0.9);
  EXPECT_EQ(c->clustering().eps_mode(), v1::EPS_PER_POINT_RANGE);
  EXPECT_DOUBLE_EQ(c->clustering().voxel_size(), 0.07);
  EXPECT_DOUBLE_EQ(c->roi().h_min(), -12.0);
  EXPECT_TRUE(c->consistency().enabled());
}

TEST(LoadDetectorConfigTest, ReadsJson) {
  const std::string path = WriteTempFile(
      "s4.json", R"({"preset": "S4", "geometry": {"nMax": 20}, "jump": {"v_max": 8}})");
  auto c = LoadDetectorConfig(path);
  ASSERT_TRUE(c.ok()) << c.status();
  EXPECT_EQ(c->clustering().min_pts(), 4);
  EXPECT_EQ(c->geometry().n_max(), 20);
  EXPECT_DOUBLE_EQ(c->jump().v_max(), 8.0);
}

TEST(LoadDetectorConfigTest, UnknownFieldsAreRejectedByName) {
  auto text = LoadDetectorConfig(WriteTempFile("typo.txtpb", "clustering { epsilon0: 0.5 }\n"));
  EXPECT_EQ(text.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(text.status().message(), HasSubstr("epsilon0"));
  EXPECT_THAT(text.status().message(), HasSubstr("typo.txtpb"));
  EXPECT_THAT(text.status().message(), HasSubstr("1:"));  // line number

  auto json = LoadDetectorConfig(WriteTempFile("typo.json", R"({"clustering": {"epsilon0": 0.5}})"));
  EXPECT_EQ(json.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(json.status().message(), HasSubstr("epsilon0"));
}

TEST(LoadDetectorConfigTest, OutOfRangeValuesInAFileNameFileAndField) {
  auto c = LoadDetectorConfig(WriteTempFile("bad.txtpb", "clustering { voxel_size: -0.1 }\n"));
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("bad.txtpb"));
  EXPECT_THAT(c.status().message(), HasSubstr("clustering.voxel_size = -0.1"));
}

TEST(LoadDetectorConfigTest, UnknownPresetInAFile) {
  auto c = LoadDetectorConfig(WriteTempFile("p.txtpb", "preset: \"ZZ\"\n"));
  EXPECT_EQ(c.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("ZZ"));
}

TEST(LoadDetectorConfigTest, MissingFileIsNotFound) {
  auto c = LoadDetectorConfig(testing::TempDir() + "/does_not_exist.txtpb");
  EXPECT_EQ(c.status().code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(c.status().message(), HasSubstr("does_not_exist.txtpb"));
}

}  // namespace
}  // namespace uavtrack::config
