# Google Benchmark binaries: speed is measured here, never asserted in tests.
# Figures and the machine they came from: bench/README.md.
add_executable(detector_benchmark detector_benchmark.cc)
target_include_directories(detector_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(detector_benchmark PRIVATE
  uavtrack_detect uavtrack_sim uavtrack_testing_pcl benchmark::benchmark uavtrack_warnings)

add_executable(jpda_benchmark jpda_benchmark.cc)
target_include_directories(jpda_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(jpda_benchmark PRIVATE uavtrack_assign benchmark::benchmark uavtrack_warnings)

add_executable(tracker_benchmark tracker_benchmark.cc)
target_include_directories(tracker_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tracker_benchmark PRIVATE
  uavtrack_track uavtrack_sim benchmark::benchmark uavtrack_warnings)

add_executable(io_benchmark io_benchmark.cc)
target_include_directories(io_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(io_benchmark PRIVATE uavtrack_io benchmark::benchmark uavtrack_warnings)

add_executable(rosbag_benchmark rosbag_benchmark.cc)
target_include_directories(rosbag_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rosbag_benchmark PRIVATE uavtrack_rosbag uavtrack_io benchmark::benchmark uavtrack_warnings)
target_compile_definitions(rosbag_benchmark PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(rosmsg_benchmark rosmsg_benchmark.cc)
target_include_directories(rosmsg_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(rosmsg_benchmark PRIVATE uavtrack_rosmsg benchmark::benchmark uavtrack_warnings)

add_executable(mcap_benchmark mcap_benchmark.cc)
target_include_directories(mcap_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mcap_benchmark PRIVATE uavtrack_mcap benchmark::benchmark uavtrack_warnings)
target_compile_definitions(mcap_benchmark PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bag_log_benchmark bag_log_benchmark.cc)
target_include_directories(bag_log_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(bag_log_benchmark PRIVATE uavtrack_rosbag uavtrack_mcap uavtrack_io benchmark::benchmark
                      uavtrack_warnings)
target_compile_definitions(bag_log_benchmark PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(sim_benchmark sim_benchmark.cc)
target_include_directories(sim_benchmark PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(sim_benchmark PRIVATE uavtrack_sim benchmark::benchmark uavtrack_warnings)

# Not a Google Benchmark: a load generator for the gRPC service (N sessions
# streaming simulated scans), with its own flags; figures in bench/README.md.
add_executable(uavtrack_load uavtrack_load.cc)
target_include_directories(uavtrack_load PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_load PRIVATE
  uavtrack_service uavtrack_sim uavtrack_wire uavtrack_cli uavtrack_warnings)
target_compile_definitions(uavtrack_load PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
