# One library per directory; each directory is one layer of the architecture.
# Includes are rooted at the repository ("lib/detect/dbscan.h").

# PCL's headers are not ours to warn about.
add_library(uavtrack_pcl INTERFACE)
target_include_directories(uavtrack_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_compile_definitions(uavtrack_pcl INTERFACE ${PCL_DEFINITIONS})

function(uavtrack_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE uavtrack_warnings)
  uavtrack_unity_build(${name})
endfunction()

uavtrack_library(uavtrack_core
  SOURCES core/pose.cc core/trajectory.cc core/track_estimate.cc core/crc32.cc
  DEPS Eigen3::Eigen absl::status absl::statusor absl::strings absl::span)

# --- lib/geo: WGS 84 geodesy (geodetic <-> ECEF, local ENU frames), beside core ---
uavtrack_library(uavtrack_geo
  SOURCES geo/wgs84.cc geo/local_enu.cc
  DEPS Eigen3::Eigen)

# --- lib/mavlink: MAVLink 2 frames and the messages the ground station sends ---
uavtrack_library(uavtrack_mavlink
  SOURCES mavlink/crc.cc mavlink/frame.cc mavlink/messages.cc
  DEPS absl::status absl::statusor absl::strings absl::span)

uavtrack_library(uavtrack_config
  SOURCES config/proto_file.cc config/field_checks.cc config/detector_config.cc config/tracker_config.cc
  DEPS uavtrack_core uavtrack_proto protobuf::libprotobuf absl::status absl::statusor absl::strings)

uavtrack_library(uavtrack_detect
  SOURCES
    detect/roi_filter.cc
    detect/voxel_downsample.cc
    detect/point_grid.cc
    detect/dbscan.cc
    detect/cluster_shape.cc
    detect/geometry_validator.cc
    detect/jump_validator.cc
    detect/consistency_validator.cc
    detect/range_image.cc
    detect/cell_gaussian.cc
    detect/floor_map.cc
    detect/static_scene_map.cc
    detect/detector.cc
    detect/detector_state.cc
  DEPS uavtrack_core uavtrack_config uavtrack_proto uavtrack_pcl absl::flat_hash_map
       ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES})

uavtrack_library(uavtrack_io
  SOURCES
    io/text_file.cc
    io/durable_file.cc
    io/pcd_file.cc
    io/tum_file.cc
    io/ground_truth_file.cc
    io/detection_file.cc
    io/recorded_log.cc
    io/track_file.cc
  DEPS uavtrack_core absl::status absl::statusor absl::strings absl::str_format absl::span)

# --- lib/metrics: counters, gauges, histograms and their Prometheus text (the server's /metrics) ---
uavtrack_library(uavtrack_metrics
  SOURCES metrics/metric_values.cc metrics/text_format.cc metrics/metric_registry.cc
  DEPS absl::status absl::statusor absl::strings absl::synchronization)

uavtrack_library(uavtrack_assign
  SOURCES assign/hungarian.cc assign/linear_assignment.cc assign/jpda_marginals.cc assign/jpda_star.cc
  DEPS Eigen3::Eigen absl::status absl::statusor absl::strings absl::flat_hash_map)

if(NOT UAVTRACK_SERVICE_ONLY)
uavtrack_library(uavtrack_eval
  SOURCES
    eval/detection_metrics.cc
    eval/detector_replay.cc
    eval/mot_metrics.cc
    eval/tracker_replay.cc
  DEPS uavtrack_core uavtrack_assign uavtrack_detect uavtrack_io uavtrack_track
       absl::strings absl::str_format absl::span absl::flat_hash_map absl::flat_hash_set)
endif()

uavtrack_library(uavtrack_cli
  SOURCES cli/command_line.cc cli/terminal.cc cli/stop_signals.cc
  DEPS absl::flags absl::flags_parse absl::flags_usage absl::flags_reflection absl::status absl::strings
       absl::synchronization)

if(NOT UAVTRACK_SERVICE_ONLY)
# --- lib/sim: simulated Mid-360 scans of a scene with target UAVs ---
uavtrack_library(uavtrack_sim
  SOURCES
    sim/shapes.cc
    sim/foliage.cc
    sim/shape_validation.cc
    sim/quadrotor.cc
    sim/scene.cc
    sim/mid360_pattern.cc
    sim/sensor_mount.cc
    sim/lidar_model.cc
    sim/visibility.cc
    sim/sim_frame.cc
    sim/mocap_track.cc
    sim/scenery.cc
    sim/flight_scenario.cc
    sim/benchmark_frame.cc
    sim/point_targets.cc
    sim/target_path.cc
    sim/observer_motion.cc
    sim/vehicle.cc
    sim/pose_noise.cc
    sim/scenario.cc
    sim/scenario_presets.cc
    sim/family_layout.cc
    sim/scenario_family.cc
    sim/scenario_stats.cc
    sim/scenario_log.cc
  DEPS uavtrack_core uavtrack_io uavtrack_config Eigen3::Eigen absl::status
       absl::statusor absl::strings absl::flat_hash_set)
endif()

# --- lib/filter: the IMM filter of one track (paper Sec. III-C1-2) ---
uavtrack_library(uavtrack_filter
  SOURCES
    filter/covariance.cc
    filter/constant_velocity.cc
    filter/kalman.cc
    filter/imm_filter.cc
  DEPS uavtrack_core Eigen3::Eigen absl::status absl::statusor absl::strings absl::span)

# --- lib/track: multi-target tracking (paper Sec. III-C3-4) ---
uavtrack_library(uavtrack_track
  SOURCES
    track/imm_parameters.cc
    track/hypothesis_check.cc
    track/hypothesis_clusters.cc
    track/hypothesiser.cc
    track/data_associator.cc
    track/hungarian_associator.cc
    track/jpda_associator.cc
    track/unresolved_jpda.cc
    track/jipda_associator.cc
    track/clutter_map.cc
    track/range_detection_probability.cc
    track/track_existence.cc
    track/track_lifecycle.cc
    track/track_initiator.cc
    track/tracker.cc
    track/tracker_state.cc
  DEPS uavtrack_core uavtrack_config uavtrack_proto uavtrack_filter uavtrack_assign
       absl::status absl::statusor absl::strings absl::span absl::flat_hash_map)

# --- lib/report: figures and reports of the experiments ---
uavtrack_library(uavtrack_report
  SOURCES report/xy_plot_svg.cc report/svg_text.cc report/plot_marks.cc report/track_plot.cc report/markdown_table.cc
  DEPS uavtrack_core Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format absl::span)

if(NOT UAVTRACK_SERVICE_ONLY)
# --- lib/experiment: the paper's experiments, end to end (simulate, detect, track, score, report) ---
uavtrack_library(uavtrack_experiment
  SOURCES experiment/scenario_run.cc experiment/family_run.cc experiment/family_experiment.cc experiment/family_report.cc experiment/paper_reference.cc experiment/paper_report.cc
  DEPS uavtrack_sim uavtrack_eval uavtrack_detect uavtrack_track uavtrack_io uavtrack_report
       absl::status absl::statusor absl::strings absl::str_format absl::synchronization)
endif()

# --- lib/session: a perception session (detectors per sensor, one tracker), what the service hosts ---
uavtrack_library(uavtrack_session
  SOURCES session/reorder_buffer.cc session/perception_session.cc session/session_checkpoint.cc
  DEPS uavtrack_core uavtrack_detect uavtrack_track absl::status absl::statusor absl::strings)

# --- lib/wire: library types on the service's wire (protobuf) and back, for server and clients ---
uavtrack_library(uavtrack_wire
  SOURCES wire/scan_codec.cc wire/frame_codec.cc
  DEPS uavtrack_core uavtrack_service_proto absl::status absl::statusor absl::strings)

# What the client programs share: channels, session tickets.
# The standard health messages (grpc.health.v1) by their field numbers, for
# health checks through the generic stub (lib/client/health.proto says why).
add_library(uavtrack_client_health_proto client/health.proto)
# protoc writes into an existing folder only; Ninja creates output folders
# itself, Makefiles do not.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/generated/lib)
target_link_libraries(uavtrack_client_health_proto PUBLIC protobuf::libprotobuf)
# The generated code includes "client/health.pb.h"; ours "lib/client/health.pb.h".
target_include_directories(uavtrack_client_health_proto PUBLIC ${PROJECT_BINARY_DIR}/generated ${PROJECT_BINARY_DIR}/generated/lib)
protobuf_generate(
  TARGET uavtrack_client_health_proto
  LANGUAGE cpp
  IMPORT_DIRS ${PROJECT_SOURCE_DIR}
  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/generated/lib)

uavtrack_library(uavtrack_client
  SOURCES client/service_client.cc client/raw_call.cc client/health.cc client/session_follower.cc
  DEPS uavtrack_wire uavtrack_service_proto uavtrack_client_health_proto gRPC::grpc++ absl::status absl::statusor
       absl::strings absl::synchronization absl::time)

# --- lib/livox: the Livox Mid-360's UDP packets, frames, control command and pose sources ---
uavtrack_library(uavtrack_livox
  SOURCES
    livox/crc.cc
    livox/packet.cc
    livox/packet_file.cc
    livox/pcap_file.cc
    livox/lvx2_file.cc
    livox/capture_log.cc
    livox/frame_assembler.cc
    livox/clock_rebaser.cc
    livox/control.cc
    livox/udp_socket.cc
    livox/pose_source.cc
  DEPS uavtrack_core uavtrack_io Threads::Threads PkgConfig::PCAP absl::status absl::statusor absl::strings
       absl::str_format absl::span absl::synchronization absl::time)

# --- lib/mcap: MCAP files (mcap.dev specification), read and written without an MCAP library ---
uavtrack_library(uavtrack_mcap
  SOURCES mcap/mcap_reader.cc mcap/mcap_records.cc mcap/mcap_chunk.cc mcap/mcap_source.cc mcap/mcap_scan.cc
          mcap/mcap_messages.cc mcap/mcap_writer.cc
  DEPS uavtrack_core PkgConfig::ZSTD PkgConfig::LZ4 absl::status absl::statusor absl::strings absl::str_format
       absl::span absl::synchronization)

# --- lib/viz: runs as MCAP files of Foxglove's well-known schemas, for Foxglove Studio (no PCL: clients link it) ---
uavtrack_library(uavtrack_viz
  SOURCES viz/descriptor_set.cc viz/scene_messages.cc viz/run_recorder.cc
  DEPS uavtrack_core uavtrack_mcap uavtrack_foxglove_proto protobuf::libprotobuf Eigen3::Eigen absl::status
       absl::statusor absl::strings absl::str_format)

# --- lib/rosmsg: ROS 1 and ROS 2 (CDR) messages decoded from their definitions ---
uavtrack_library(uavtrack_rosmsg
  SOURCES rosmsg/message_schema.cc rosmsg/builtin_definitions.cc rosmsg/message_reader.cc rosmsg/decode.cc
          rosmsg/decode_points.cc rosmsg/decode_poses.cc
  DEPS uavtrack_core Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format absl::span)

# --- lib/rosbag: ROS 1 bags, ROS 2 bags (sqlite3, MCAP) and MCAP files as scan logs ---
uavtrack_library(uavtrack_rosbag
  SOURCES rosbag/mcap_store.cc rosbag/ros1_store.cc rosbag/ros2_bag.cc rosbag/sqlite_store.cc rosbag/open_store.cc
          rosbag/ros1_bag_records.cc rosbag/topic_roles.cc rosbag/tf_tree.cc rosbag/bag_log.cc
  DEPS uavtrack_core uavtrack_io uavtrack_mcap uavtrack_rosmsg PkgConfig::SQLITE3 uavtrack_rosbag_storage absl::status absl::statusor
       absl::strings absl::str_format absl::span absl::synchronization absl::flat_hash_map absl::flat_hash_set)

# --- lib/input: --log PATH told apart by content (log directory, Mid-360 recording, ROS recording) ---
uavtrack_library(uavtrack_input
  SOURCES input/open_log.cc
  DEPS uavtrack_io uavtrack_livox uavtrack_rosbag absl::status absl::statusor absl::strings)
# The programs' --log flags, defined once for the tools and the replay.
uavtrack_library(uavtrack_input_flags
  SOURCES input/log_flags.cc
  DEPS uavtrack_input uavtrack_io absl::flags absl::status absl::statusor absl::strings)
