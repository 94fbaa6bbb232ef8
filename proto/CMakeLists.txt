# The wire and file contract: generated C++ for every message in proto/.
# Generated sources land in the build tree; includes are rooted at proto/ so
# that code writes #include "uavtrack/v1/detector_config.pb.h".
add_library(uavtrack_proto
  uavtrack/v1/detector_config.proto
  uavtrack/v1/tracker_config.proto
  uavtrack/v1/session_state.proto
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
add_library(uavtrack_service_proto uavtrack/v1/perception_service.proto uavtrack/v1/persisted_session.proto)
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

# Foxglove's well-known schemas (foxglove/*.proto, written from
# docs.foxglove.dev), the messages of the MCAP files lib/viz writes for
# Foxglove Studio.
add_library(uavtrack_foxglove_proto
  foxglove/ArrowPrimitive.proto foxglove/Color.proto foxglove/CubePrimitive.proto foxglove/FrameTransform.proto
  foxglove/KeyValuePair.proto foxglove/LinePrimitive.proto foxglove/PackedElementField.proto foxglove/Point3.proto
  foxglove/PointCloud.proto foxglove/Pose.proto foxglove/Quaternion.proto foxglove/SceneEntity.proto
  foxglove/SceneEntityDeletion.proto foxglove/SceneUpdate.proto foxglove/SpherePrimitive.proto
  foxglove/TextPrimitive.proto foxglove/Vector3.proto)
target_link_libraries(uavtrack_foxglove_proto PUBLIC protobuf::libprotobuf)
target_include_directories(uavtrack_foxglove_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(
  TARGET uavtrack_foxglove_proto
  LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR}
)
