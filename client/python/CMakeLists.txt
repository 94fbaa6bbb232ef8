# The Python client's generated stubs (client/python/README.md): protoc's
# messages (and their .pyi type stubs) for the service's .proto files and
# grpc_python_plugin's service stub, generated into this directory of the
# build tree (build/client/python/) as the package uavtrack.v1, by which the
# generated modules import each other ("from uavtrack.v1 import
# detector_config_pb2"). Never committed. The package uavtrack_client
# itself is plain source (client/python/uavtrack_client/): PYTHONPATH takes
# both directories.
#
# Debian's protobuf-compiler-grpc ships the plugin beside grpc_cpp_plugin;
# Debian's python3-protobuf runs what Debian's protoc writes (both 3.21).
find_program(UAVTRACK_GRPC_PYTHON_PLUGIN grpc_python_plugin REQUIRED)

set(proto_dir ${PROJECT_SOURCE_DIR}/proto)
set(out_dir ${CMAKE_CURRENT_BINARY_DIR})
set(message_protos uavtrack/v1/detector_config.proto uavtrack/v1/tracker_config.proto
                   uavtrack/v1/perception_service.proto)
set(sources)
set(outputs ${out_dir}/uavtrack/__init__.py ${out_dir}/uavtrack/v1/__init__.py
            ${out_dir}/uavtrack/v1/perception_service_pb2_grpc.py)
foreach(proto ${message_protos})
  list(APPEND sources ${proto_dir}/${proto})
  string(REGEX REPLACE "\\.proto$" "" stem ${proto})
  list(APPEND outputs ${out_dir}/${stem}_pb2.py ${out_dir}/${stem}_pb2.pyi)
endforeach()

add_custom_command(
  OUTPUT ${outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}/uavtrack/v1
  COMMAND protobuf::protoc -I${proto_dir} --python_out=${out_dir} --pyi_out=${out_dir} ${sources}
  COMMAND protobuf::protoc -I${proto_dir} --grpc_python_out=${out_dir}
          --plugin=protoc-gen-grpc_python=${UAVTRACK_GRPC_PYTHON_PLUGIN} ${proto_dir}/uavtrack/v1/perception_service.proto
  # Regular packages, so that no other "uavtrack" directory on the path can
  # merge into this one as a namespace package would.
  COMMAND ${CMAKE_COMMAND} -E touch ${out_dir}/uavtrack/__init__.py ${out_dir}/uavtrack/v1/__init__.py
  DEPENDS ${sources}
  COMMENT "Generating the Python stubs of proto/uavtrack/v1 into ${out_dir}"
  VERBATIM)
add_custom_target(uavtrack_python_stubs ALL DEPENDS ${outputs})
