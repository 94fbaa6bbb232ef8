# The gRPC service: a thin layer over lib/session, hosted with
# health, reflection, TLS and graceful shutdown by PerceptionServer.
# SHA-256 of the access tokens kept with --state_dir (token_hash.cc):
# OpenSSL's libcrypto, which gRPC links already.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
add_library(uavtrack_service
  frame_broadcaster.cc
  metrics_endpoint.cc
  perception_server.cc
  perception_service_impl.cc
  producer_streams.cc
  server_options.cc
  service_core.cc
  service_metrics.cc
  session_id.cc
  session_registry.cc
  session_store.cc
  subscriber_stream.cc
  token_hash.cc
  worker_pool.cc)
target_include_directories(uavtrack_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavtrack_service
  PUBLIC uavtrack_session uavtrack_wire uavtrack_metrics uavtrack_service_proto gRPC::grpc++ absl::synchronization
         absl::time
  PRIVATE gRPC::grpc++_reflection PkgConfig::CPP_HTTPLIB uavtrack_io OpenSSL::Crypto uavtrack_warnings)
uavtrack_unity_build(uavtrack_service)
# httplib.h includes <resolv.h>, whose macro _res breaks Eigen's headers
# included after it in one translation unit: compiled on its own.
set_source_files_properties(metrics_endpoint.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_executable(server_uavtrack_server main.cc)
set_target_properties(server_uavtrack_server PROPERTIES OUTPUT_NAME uavtrack_server)
target_link_libraries(server_uavtrack_server PRIVATE uavtrack_service uavtrack_cli uavtrack_warnings)
