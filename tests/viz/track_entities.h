// What a run's MCAP file (lib/viz) says of its tracks, for the tests of the
// programs that write one: every track entity by its frame's log time and
// id, checked against the tracks CSV of the same run.
#ifndef UAVTRACK_TESTS_VIZ_TRACK_ENTITIES_H_
#define UAVTRACK_TESTS_VIZ_TRACK_ENTITIES_H_

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "foxglove/SceneUpdate.pb.h"
#include "gtest/gtest.h"
#include "lib/core/track_estimate.h"
#include "tests/mcap/mcap_test_parser.h"

namespace uavtrack::viz_testing {

using TrackEntities = std::map<std::pair<uint64_t, std::string>, foxglove::SceneEntity>;

inline TrackEntities TrackEntitiesOf(const mcap_test::ParsedMcap& parsed) {
  TrackEntities entities;
  for (const mcap_test::TestMessage* m : parsed.OnTopic("/uavtrack/tracks")) {
    foxglove::SceneUpdate update;
    EXPECT_TRUE(update.ParseFromString(m->data));
    for (const foxglove::SceneEntity& e : update.entities()) entities[{m->log_time, e.id()}] = e;
  }
  return entities;
}

// Each row is the entity of its id in the update of its time, at its
// position and labelled "<id> <status>", and there are no other entities.
inline void ExpectRowsAreTheEntities(const std::vector<TrackEstimate>& rows, const TrackEntities& entities) {
  EXPECT_EQ(entities.size(), rows.size());
  for (const TrackEstimate& row : rows) {
    const auto e = entities.find({static_cast<uint64_t>(row.t_ns), std::to_string(row.track_id)});
    ASSERT_NE(e, entities.end()) << "track " << row.track_id << " at " << row.t_ns;
    const auto& position = e->second.spheres(0).pose().position();
    EXPECT_EQ(position.x(), row.position.x());
    EXPECT_EQ(position.y(), row.position.y());
    EXPECT_EQ(position.z(), row.position.z());
    EXPECT_EQ(e->second.texts(0).text(), std::to_string(row.track_id) + " " + std::string(TrackStatusName(row.status)));
  }
}

}  // namespace uavtrack::viz_testing

#endif  // UAVTRACK_TESTS_VIZ_TRACK_ENTITIES_H_
