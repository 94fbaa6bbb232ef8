// uavtrack_inspect on LVX2 recordings (tests/livox/fixtures/make_lvx2.py):
// it names the format, the device it reads (the first Mid-360, not the HAP
// listed before it) and what it skipped, and the frames the tools get.
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/run_command.h"

namespace uavtrack {
namespace {

using ::testing::HasSubstr;
using testing_util::RunCommand;

TEST(InspectLvx2Test, SaysWhichDeviceItReadsAndWhatItSkipped) {
  const std::string fixtures = " tests/livox/fixtures/";
  const auto r = RunCommand(std::string(UAVTRACK_INSPECT_BIN) + fixtures + "stream.lvx2" + fixtures +
                            "stream_three_devices.lvx2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("format: LVX2 recording (Livox Viewer 2)"));
  EXPECT_THAT(r.output, HasSubstr("(SN MID360TEST000112) of 1; 3 frames, 11 packages"));
  EXPECT_THAT(r.output, HasSubstr("(SN MID360TEST000112) of 3; 3 frames, 27 packages"));
  EXPECT_THAT(r.output, HasSubstr("skipped: 14 of other devices, 1 IMU, 1 of other data types"));
  EXPECT_THAT(r.output, HasSubstr("3 frames, first at t_ns 3000000000, over 0.200 s (10.00 Hz)"));
}

}  // namespace
}  // namespace uavtrack
