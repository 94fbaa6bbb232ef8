# The client programs: thin programs over lib/client and the
# generated stubs. Each binary is named after its file.
add_library(uavtrack_client_programs
  log_replay.cc
  mcap_recording.cc
  progress_line.cc
  scan_source.cc
  track_board.cc)
# The web map's page (web/), embedded into the ground station at build time
# as byte arrays (embed_web_assets.cmake), so the binary serves it alone.
set(uavtrack_web_files index.html map.js style.css favicon.svg)
list(TRANSFORM uavtrack_web_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/web/ OUTPUT_VARIABLE uavtrack_web_paths)
string(REPLACE ";" "," uavtrack_web_list "${uavtrack_web_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DFILES=${uavtrack_web_list}
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_web_assets.cmake ${uavtrack_web_paths}
  COMMENT "Embedding the web map's page (client/web/)"
  VERBATIM)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The ground station's session following and its outputs (station/).
add_library(uavtrack_ground_station
  station/file_outputs.cc
  station/ground_station.cc
  station/mcap_output.cc
  station/svg_output.cc
  station/table_output.cc
  station/track_table.cc
  station/web_assets.cc
  station/web_map_access.cc
  station/web_map_output.cc
  station/web_map_queue.cc
  station/web_map_state.cc
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets_data.cc)
target_include_directories(uavtrack_ground_station PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_ground_station
  PUBLIC uavtrack_client_programs uavtrack_connection_flags uavtrack_cli uavtrack_report absl::synchronization
         absl::time
  PRIVATE PkgConfig::CPP_HTTPLIB uavtrack_warnings)
# --mavlink (station/mavlink_output.h): the confirmed tracks as ADSB_VEHICLE
# over UDP, their WGS 84 positions from lib/geo, the frames from lib/mavlink.
target_sources(uavtrack_ground_station PRIVATE station/mavlink_output.cc station/udp_sender.cc)
target_link_libraries(uavtrack_ground_station PUBLIC uavtrack_geo uavtrack_mavlink)
uavtrack_unity_build(uavtrack_ground_station)
target_include_directories(uavtrack_client_programs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_client_programs
  PUBLIC uavtrack_client uavtrack_wire uavtrack_io uavtrack_input uavtrack_config uavtrack_viz absl::flags
         absl::synchronization absl::time
  PRIVATE uavtrack_warnings)
uavtrack_unity_build(uavtrack_client_programs)
# The flags, a library each so that a program's --help lists only the flags
# it links: the connection (every client) and a created session's config
# (only the programs that create sessions).
add_library(uavtrack_connection_flags connection_flags.cc)
target_include_directories(uavtrack_connection_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_connection_flags PUBLIC uavtrack_client absl::flags PRIVATE uavtrack_warnings)
add_library(uavtrack_session_config_flags session_config_flags.cc)
target_include_directories(uavtrack_session_config_flags PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_session_config_flags
  PUBLIC uavtrack_config uavtrack_service_proto absl::flags absl::statusor PRIVATE uavtrack_warnings)

foreach(program uavtrack_replay uavtrack_session uavtrack_ground_station)
  add_executable(client_${program} ${program}.cc)
  set_target_properties(client_${program} PROPERTIES OUTPUT_NAME ${program})
  target_link_libraries(client_${program}
    PRIVATE uavtrack_client_programs uavtrack_connection_flags uavtrack_cli uavtrack_report uavtrack_warnings)
endforeach()
target_link_libraries(client_uavtrack_replay PRIVATE uavtrack_session_config_flags)
target_link_libraries(client_uavtrack_session PRIVATE uavtrack_session_config_flags)
target_link_libraries(client_uavtrack_ground_station PRIVATE uavtrack_ground_station)
# The replay's --log and the flags of what it reads, as the tools take them.
target_link_libraries(client_uavtrack_replay PRIVATE uavtrack_input_flags)

# --- The Livox Mid-360 bridge: its logic in a library the tests drive ---
add_library(uavtrack_livox_bridge livox_bridge.cc)
target_include_directories(uavtrack_livox_bridge PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_livox_bridge
  PUBLIC uavtrack_livox uavtrack_client uavtrack_wire gRPC::grpc++ absl::synchronization absl::time
  PRIVATE uavtrack_warnings)
add_executable(client_uavtrack_livox_bridge uavtrack_livox_bridge.cc)
set_target_properties(client_uavtrack_livox_bridge PROPERTIES OUTPUT_NAME uavtrack_livox_bridge)
target_link_libraries(client_uavtrack_livox_bridge
  PRIVATE uavtrack_livox_bridge uavtrack_client_programs uavtrack_connection_flags uavtrack_session_config_flags
          uavtrack_cli absl::flags uavtrack_warnings)

# uavtrack_health_check: grpc.health.v1 Check, exit 0 when SERVING; the
# container and compose health checks run it (deploy/).
add_executable(client_uavtrack_health_check uavtrack_health_check.cc)
set_target_properties(client_uavtrack_health_check PROPERTIES OUTPUT_NAME uavtrack_health_check)
target_link_libraries(client_uavtrack_health_check PRIVATE uavtrack_client uavtrack_cli uavtrack_warnings)
