# The wire and file contract: generated C++ for every message in proto/.
# Generated sources land in the build tree; includes are rooted at proto/ so
# that code writes #include "uavtrack/v1/detector_config.pb.h".
add_library(uavtrack_proto
  uavtrack/v1/detector_config.proto
  uavtrack/v1/tracker_config.proto
)
target_link_libraries(uavtrack_proto PUBLIC protobuf::libprotobuf)
target_include_directories(uavtrack_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(
  TARGET uavtrack_proto
  LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}
)

# The service contract: messages and the gRPC stubs.
add_library(uavtrack_service_proto uavtrack/v1/perception_service.proto)
target_link_libraries(uavtrack_service_proto PUBLIC uavtrack_proto gRPC::grpc++ protobuf::libprotobuf)
target_include_directories(uavtrack_service_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(
  TARGET uavtrack_service_proto
  LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}
)
protobuf_generate(
  TARGET uavtrack_service_proto
  LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}
)
