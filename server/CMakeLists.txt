# The gRPC service: a thin layer over lib/session, hosted with
# health, reflection, TLS and graceful shutdown by PerceptionServer.
add_library(uavtrack_service
  frame_broadcaster.cc
  perception_server.cc
  perception_service_impl.cc
  server_options.cc
  session_id.cc
  session_registry.cc)
target_include_directories(uavtrack_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_service
  PUBLIC uavtrack_session uavtrack_wire uavtrack_service_proto gRPC::grpc++ absl::synchronization absl::time
  PRIVATE gRPC::grpc++_reflection uavtrack_warnings)
uavtrack_unity_build(uavtrack_service)

add_executable(server_uavtrack_server main.cc)
set_target_properties(server_uavtrack_server PROPERTIES OUTPUT_NAME uavtrack_server)
target_link_libraries(server_uavtrack_server PRIVATE uavtrack_service uavtrack_cli uavtrack_warnings)
