// Where the sim tests find the recorded flights: data/mocap of the source
// tree, wherever the test binary runs from.
#ifndef UAVTRACK_TESTS_SIM_MOCAP_DATA_H_
#define UAVTRACK_TESTS_SIM_MOCAP_DATA_H_

#include <string>

namespace uavtrack::sim {

inline std::string MocapPath(const std::string& file) {
  return std::string(UAVTRACK_SIM_MOCAP_DIR) + "/" + file;
}

}  // namespace uavtrack::sim

#endif  // UAVTRACK_TESTS_SIM_MOCAP_DATA_H_
