# One test binary per library module; names mirror lib/ (lib/detect/dbscan.cc
# is tested by tests/detect/dbscan_test.cc). Every TEST is its own ctest test.

function(uavtrack_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main uavtrack_warnings)
  uavtrack_unity_build(${name})
  # The code under test is the libraries', built as the build type says; a
  # test body is mostly assertions and gtest/Eigen templates, which -O3
  # makes slow to compile and barely faster to run (same IEEE results: no
  # fast-math, no FMA contraction in ISO C++ mode).
  if(CMAKE_BUILD_TYPE MATCHES "^(Release|RelWithDebInfo)$")
    target_compile_options(${name} PRIVATE -O1)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "UAVTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${ARG_PROPERTIES}
    DISCOVERY_TIMEOUT 60)
endfunction()

# The npm test oracles (tests/fixtures/package.json) installed into their
# cache once, before any test that runs them: on a fresh machine that takes
# minutes, which no test's own wait for its oracle's first line should count.
add_test(NAME NpmOracles COMMAND bash -c ". tests/fixtures/npm_env.sh" WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(NpmOracles PROPERTIES FIXTURES_SETUP npm_oracles TIMEOUT 900)

uavtrack_test(core_test
  SOURCES core/pose_test.cc core/trajectory_test.cc core/crc32_test.cc
  DEPS uavtrack_core)

# WGS 84 geodesy, checked against PROJ (tests/fixtures/geo/pyproj_oracle.py).
uavtrack_test(geo_test
  SOURCES geo/wgs84_test.cc geo/local_enu_test.cc
  DEPS uavtrack_geo)

# MAVLink 2 frames and messages; CRC_EXTRA computed from the definitions.
uavtrack_test(mavlink_test
  SOURCES mavlink/crc_test.cc mavlink/frame_test.cc mavlink/messages_test.cc
  DEPS uavtrack_mavlink)

uavtrack_test(config_test
  SOURCES config/proto_file_test.cc config/field_checks_test.cc config/detector_config_test.cc
          config/tracker_config_test.cc
  DEPS uavtrack_config uavtrack_proto)

uavtrack_test(detect_test
  SOURCES
    detect/roi_filter_test.cc
    detect/voxel_downsample_test.cc
    detect/point_grid_test.cc
    detect/dbscan_test.cc
    detect/cluster_shape_test.cc
    detect/geometry_validator_test.cc
    detect/jump_validator_test.cc
    detect/consistency_validator_test.cc
    detect/detector_test.cc
    detect/static_scene_map_test.cc
  DEPS uavtrack_detect uavtrack_testing_pcl)

uavtrack_test(assign_test
  SOURCES assign/linear_assignment_test.cc assign/jpda_marginals_test.cc assign/jpda_star_test.cc
  DEPS uavtrack_assign)

uavtrack_test(eval_test
  SOURCES
    eval/detection_metrics_test.cc
    eval/detector_replay_test.cc
    eval/mot_metrics_test.cc
    eval/tracker_replay_test.cc
  DEPS uavtrack_eval uavtrack_sim)
target_compile_definitions(eval_test PRIVATE UAVTRACK_MOCAP_DIR="${PROJECT_SOURCE_DIR}/data/mocap")

uavtrack_test(tools_test
  SOURCES tools/tools_test.cc tools/mot_tool_test.cc tools/track_tool_test.cc tools/experiment_tool_test.cc
          tools/recording_input_test.cc tools/lvx2_inspect_test.cc
          tools/mcap_output_test.cc tools/ros_input_test.cc cli/terminal_test.cc
  DEPS uavtrack_io uavtrack_livox uavtrack_viz uavtrack_cli util)
add_dependencies(tools_test tool_uavtrack_detect tool_uavtrack_simulate tool_uavtrack_mot
                 tool_uavtrack_track tool_uavtrack_experiment tool_uavtrack_inspect)
target_compile_definitions(tools_test PRIVATE
  UAVTRACK_DETECT_BIN="$<TARGET_FILE:tool_uavtrack_detect>"
  UAVTRACK_SIMULATE_BIN="$<TARGET_FILE:tool_uavtrack_simulate>"
  UAVTRACK_MOT_BIN="$<TARGET_FILE:tool_uavtrack_mot>"
  UAVTRACK_TRACK_BIN="$<TARGET_FILE:tool_uavtrack_track>"
  UAVTRACK_EXPERIMENT_BIN="$<TARGET_FILE:tool_uavtrack_experiment>"
  UAVTRACK_INSPECT_BIN="$<TARGET_FILE:tool_uavtrack_inspect>")

# --- tests/sim ---
uavtrack_test(sim_test
  SOURCES
    sim/shapes_test.cc
    sim/shape_validation_test.cc
    sim/quadrotor_test.cc
    sim/scene_test.cc
    sim/mid360_pattern_test.cc
    sim/sensor_mount_test.cc
    sim/lidar_model_test.cc
    sim/visibility_test.cc
    sim/sim_frame_test.cc
    sim/mocap_track_test.cc
    sim/scenery_test.cc
    sim/flight_scenario_test.cc
    sim/benchmark_frame_test.cc
    sim/point_targets_test.cc
    sim/target_path_test.cc
    sim/scenario_test.cc
    sim/scenario_presets_test.cc
    sim/scenario_stats_test.cc
    sim/scenario_family_test.cc
    sim/foliage_test.cc
    sim/vehicle_test.cc
    sim/pose_noise_test.cc
    sim/family_layout_test.cc
  DEPS uavtrack_sim)
# The recorded flights the scenarios replay (data/mocap/README.md).
target_compile_definitions(sim_test PRIVATE
  UAVTRACK_SIM_MOCAP_DIR="${PROJECT_SOURCE_DIR}/data/mocap")

uavtrack_test(io_test
  SOURCES
    io/text_file_test.cc
    io/durable_file_test.cc
    io/pcd_file_test.cc
    io/tum_file_test.cc
    io/ground_truth_file_test.cc
    io/detection_file_test.cc
    io/recorded_log_test.cc
    io/track_file_test.cc
  DEPS uavtrack_io uavtrack_pcl ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})

uavtrack_test(filter_test
  SOURCES
    filter/covariance_test.cc
    filter/constant_velocity_test.cc
    filter/kalman_test.cc
    filter/imm_filter_test.cc
  DEPS uavtrack_filter)

uavtrack_test(track_test
  SOURCES
    track/imm_parameters_test.cc
    track/hypothesiser_test.cc
    track/hungarian_associator_test.cc
    track/jpda_associator_test.cc
    track/unresolved_jpda_test.cc
    track/jipda_associator_test.cc
    track/jipda_models_test.cc
    track/proximity_test.cc
    track/track_existence_test.cc
    track/track_lifecycle_test.cc
    track/track_initiator_test.cc
    track/tracker_test.cc
  DEPS uavtrack_track uavtrack_sim uavtrack_eval)

# --- tests/report ---
uavtrack_test(report_test
  SOURCES report/xy_plot_svg_test.cc report/track_plot_test.cc report/markdown_table_test.cc
  DEPS uavtrack_report)

# --- tests/experiment ---
uavtrack_test(experiment_test
  SOURCES experiment/paper_reference_test.cc experiment/paper_report_test.cc experiment/scenario_run_test.cc
    experiment/family_run_test.cc
  DEPS uavtrack_experiment)
target_compile_definitions(experiment_test PRIVATE UAVTRACK_MOCAP_DIR="${PROJECT_SOURCE_DIR}/data/mocap")

# --- tests/session ---
uavtrack_test(session_test
  SOURCES session/reorder_buffer_test.cc session/perception_session_test.cc session/session_checkpoint_test.cc
  DEPS uavtrack_session uavtrack_sim)

# --- tests/wire ---
uavtrack_test(wire_test
  SOURCES wire/scan_codec_test.cc
  DEPS uavtrack_wire)

# --- tests/metrics: the registry and its Prometheus text, against hand-written expositions ---
uavtrack_test(metrics_test
  SOURCES metrics/metric_registry_test.cc
  DEPS uavtrack_metrics)

# --- tests/server: the real server on an ephemeral loopback port ---
# The standard health and reflection messages the tests speak, as raw bytes.
add_library(uavtrack_standard_services_proto ${CMAKE_CURRENT_SOURCE_DIR}/server/standard_services.proto)
target_link_libraries(uavtrack_standard_services_proto PUBLIC protobuf::libprotobuf)
target_include_directories(uavtrack_standard_services_proto PUBLIC ${PROJECT_BINARY_DIR}/tests)
protobuf_generate(
  TARGET uavtrack_standard_services_proto
  LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/tests)
uavtrack_test(server_test
  SOURCES server/perception_service_test.cc server/perception_server_test.cc server/scale_out_test.cc
          server/metrics_endpoint_test.cc server/worker_pool_test.cc
  DEPS uavtrack_service uavtrack_client uavtrack_sim uavtrack_testing_server uavtrack_standard_services_proto
       absl::synchronization absl::time PkgConfig::CPP_HTTPLIB)
# httplib.h's <resolv.h> and Eigen do not share a translation unit (server/CMakeLists.txt).
set_source_files_properties(server/metrics_endpoint_test.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(server_test server_uavtrack_server)
target_compile_definitions(server_test PRIVATE UAVTRACK_SERVER_BIN="$<TARGET_FILE:server_uavtrack_server>")
# --state_dir: session files, and a server killed with SIGKILL and restarted.
uavtrack_test(state_dir_test
  SOURCES server/state_dir_test.cc
  DEPS uavtrack_service uavtrack_sim uavtrack_testing_server)
add_dependencies(state_dir_test server_uavtrack_server)
target_compile_definitions(state_dir_test PRIVATE UAVTRACK_SERVER_BIN="$<TARGET_FILE:server_uavtrack_server>")

# --- tests/client: the client programs end to end, as separate processes ---
uavtrack_test(client_test
  SOURCES client/end_to_end_test.cc client/scan_source_test.cc client/track_board_test.cc client/session_follower_test.cc
          client/ground_station_mcap_test.cc client/interruption_test.cc client/track_table_test.cc
          client/station_outputs_test.cc client/progress_line_test.cc
  DEPS uavtrack_client_programs uavtrack_ground_station uavtrack_livox uavtrack_sim uavtrack_service
       uavtrack_testing_server)
add_dependencies(client_test server_uavtrack_server client_uavtrack_replay client_uavtrack_session
                 client_uavtrack_ground_station client_uavtrack_livox_bridge tool_uavtrack_track)
target_compile_definitions(client_test PRIVATE
  UAVTRACK_SERVER_BIN="$<TARGET_FILE:server_uavtrack_server>"
  UAVTRACK_TRACK_BIN="$<TARGET_FILE:tool_uavtrack_track>"
  UAVTRACK_REPLAY_BIN="$<TARGET_FILE:client_uavtrack_replay>"
  UAVTRACK_SESSION_BIN="$<TARGET_FILE:client_uavtrack_session>"
  UAVTRACK_GROUND_STATION_BIN="$<TARGET_FILE:client_uavtrack_ground_station>"
  UAVTRACK_LIVOX_BRIDGE_BIN="$<TARGET_FILE:client_uavtrack_livox_bridge>")
# The ground station's table and the replay's progress bar on tmux terminals
# of 60 and 80 columns, against the real server.
add_test(NAME ClientsOnATerminal
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/terminal_output_test.py
                 $<TARGET_FILE:server_uavtrack_server> $<TARGET_FILE:client_uavtrack_session>
                 $<TARGET_FILE:client_uavtrack_replay> $<TARGET_FILE:client_uavtrack_ground_station>
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/ros/source_log)
# The ground station's SVG map, in-process with a fake clock (no server, no
# processes): a binary of its own, quick to build and run.
uavtrack_test(svg_output_test
  SOURCES client/svg_output_test.cc
  DEPS uavtrack_ground_station)

# The ground station's web map (--http): its JSON, queue and access rules,
# and the output on an ephemeral loopback port, in process...
uavtrack_test(web_map_test
  SOURCES client/web_map_state_test.cc client/web_map_output_test.cc
  DEPS uavtrack_ground_station PkgConfig::CPP_HTTPLIB protobuf::libprotobuf)
# ...and the page in headless Chromium (puppeteer-core, a pinned test
# oracle) against the real server, station and replay; its screenshots are
# left in the build tree (docs/images/ has a copy).
add_test(NAME WebMapInABrowser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/client/web_map_browser_test.sh
                 $<TARGET_FILE:server_uavtrack_server> $<TARGET_FILE:client_uavtrack_session>
                 $<TARGET_FILE:client_uavtrack_replay> $<TARGET_FILE:client_uavtrack_ground_station>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/web_map)
set_tests_properties(WebMapInABrowser PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED npm_oracles)

# The Python client (client/python) against the real server and replay, and
# its example print_tracks.py run as a user runs it: Debian's python3, the
# stubs generated at build time (uavtrack_python_stubs) and the module on
# PYTHONPATH.
set(python_client_test_environment
  "PYTHONPATH=${PROJECT_BINARY_DIR}/client/python:${PROJECT_SOURCE_DIR}/client/python"
  "PYTHONDONTWRITEBYTECODE=1"  # no __pycache__ in the source tree
  "UAVTRACK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "UAVTRACK_SERVER_BIN=$<TARGET_FILE:server_uavtrack_server>"
  "UAVTRACK_REPLAY_BIN=$<TARGET_FILE:client_uavtrack_replay>")
add_test(NAME PythonClient COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/python/client_test.py)
add_test(NAME PythonPrintTracksExample
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/client/python/print_tracks_test.py)
set_tests_properties(PythonClient PythonPrintTracksExample
                     PROPERTIES TIMEOUT 120 ENVIRONMENT "${python_client_test_environment}")
# uavtrack_server --metrics_address: sessions driven from Python (the client,
# raw stubs and uavtrack_replay), /metrics scraped over loopback and parsed
# strictly, by a parser of the format's specification and by Debian's
# python3-prometheus-client.
add_test(NAME MetricsScrape COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/server/metrics_scrape_test.py)
set_tests_properties(MetricsScrape PROPERTIES TIMEOUT 120 ENVIRONMENT "${python_client_test_environment}")

# The ground station's --mavlink: in process against a loopback socket, and
# the real programs with node-mavlink (a pinned npm oracle,
# client/mavlink_listener.cjs) as the ground control station, its messages
# checked against the station's CSV with PROJ (client/mavlink_csv_check.py).
uavtrack_test(mavlink_output_test
  SOURCES client/mavlink_output_test.cc client/ground_station_mavlink_test.cc
  DEPS uavtrack_ground_station uavtrack_livox uavtrack_testing_server
  PROPERTIES FIXTURES_REQUIRED npm_oracles)
add_dependencies(mavlink_output_test server_uavtrack_server client_uavtrack_replay client_uavtrack_session
                 client_uavtrack_ground_station)
target_compile_definitions(mavlink_output_test PRIVATE
  UAVTRACK_SERVER_BIN="$<TARGET_FILE:server_uavtrack_server>"
  UAVTRACK_REPLAY_BIN="$<TARGET_FILE:client_uavtrack_replay>"
  UAVTRACK_SESSION_BIN="$<TARGET_FILE:client_uavtrack_session>"
  UAVTRACK_GROUND_STATION_BIN="$<TARGET_FILE:client_uavtrack_ground_station>")

# --- tests/deploy: the entrypoint, the systemd unit's command line and the manifests against the real server ---
# The clients of a sensor host or a ground station carry no PCL.
add_test(NAME ClientsLinkNoPcl
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client/links_no_pcl_test.sh
                 $<TARGET_FILE:client_uavtrack_ground_station> $<TARGET_FILE:client_uavtrack_replay>
                 $<TARGET_FILE:client_uavtrack_livox_bridge> $<TARGET_FILE:client_uavtrack_session>
                 $<TARGET_FILE:client_uavtrack_health_check>)
# The server loads PCL's common and filters (with their own dependencies)
# and no VTK: what the runtime image installs (deploy/README.md, Image).
add_test(NAME ServerLinksNoVtk
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/server_links_test.sh $<TARGET_FILE:server_uavtrack_server>)
# deploy/k8s against the Kubernetes API schemas (pinned npm kubernetes-models,
# no cluster), and the compose file as Debian's docker-compose 1.29 reads it.
add_test(NAME KubernetesManifestsValidate
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/k8s_validate_test.sh ${PROJECT_SOURCE_DIR}/deploy/k8s)
add_test(NAME ComposeConfig
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/compose_config_test.py
                 ${PROJECT_SOURCE_DIR}/deploy/docker-compose.yml)
set_tests_properties(KubernetesManifestsValidate ComposeConfig PROPERTIES TIMEOUT 300)
set_tests_properties(KubernetesManifestsValidate PROPERTIES FIXTURES_REQUIRED npm_oracles)
# The compose demo's script (deploy/demo.sh) with the build tree's programs.
add_test(NAME ComposeDemoScript
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/demo_test.sh $<TARGET_FILE:server_uavtrack_server>
                 $<TARGET_FILE_DIR:client_uavtrack_replay> $<TARGET_FILE:tool_uavtrack_simulate>)

uavtrack_test(deploy_test
  SOURCES deploy/deploy_test.cc deploy/yaml_subset.cc
  DEPS uavtrack_client uavtrack_detect uavtrack_track uavtrack_testing_server absl::time)
add_dependencies(deploy_test server_uavtrack_server client_uavtrack_health_check)
target_compile_definitions(deploy_test PRIVATE
  UAVTRACK_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy"
  UAVTRACK_SERVER_BIN="$<TARGET_FILE:server_uavtrack_server>"
  UAVTRACK_HEALTH_CHECK_BIN="$<TARGET_FILE:client_uavtrack_health_check>")

# --- tests/livox and tests/client/livox_*: the Mid-360 bridge ---
uavtrack_test(livox_test
  SOURCES
    livox/packet_test.cc
    livox/frame_assembler_test.cc
    livox/clock_rebaser_test.cc
    livox/control_test.cc
    livox/pose_source_test.cc
    livox/packet_file_test.cc
    livox/pcap_file_test.cc
    livox/lvx2_file_test.cc
  DEPS uavtrack_livox uavtrack_io)
uavtrack_test(livox_bridge_test
  SOURCES client/livox_bridge_test.cc
  DEPS uavtrack_livox_bridge uavtrack_service uavtrack_sim uavtrack_detect uavtrack_testing_server
       absl::synchronization absl::time)

# --- tests/mcap, tests/rosmsg, tests/rosbag: recordings of ROS messages ---
uavtrack_test(mcap_test
  SOURCES mcap/mcap_reader_test.cc mcap/mcap_writer_test.cc
  DEPS uavtrack_mcap)
# --- tests/viz: runs as MCAP for Foxglove Studio, read back by tests/mcap/mcap_test_parser.h ---
uavtrack_test(viz_test
  SOURCES viz/scene_messages_test.cc viz/run_recorder_test.cc
  DEPS uavtrack_viz)
uavtrack_test(rosmsg_test
  SOURCES rosmsg/message_schema_test.cc rosmsg/decode_test.cc
  DEPS uavtrack_rosmsg)
uavtrack_test(rosbag_test
  SOURCES rosbag/mcap_store_test.cc rosbag/ros1_store_test.cc rosbag/ros2_bag_test.cc rosbag/bag_log_test.cc
          rosbag/topic_roles_test.cc rosbag/tf_tree_test.cc
  DEPS uavtrack_rosbag uavtrack_io)

# --- tests/code: the style guide's limits, checked on the source tree ---
add_test(NAME function_length
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/code/function_length_test.sh ${PROJECT_SOURCE_DIR})
