"""The generated messages and service stub (package uavtrack.v1).

They are generated at build time from proto/uavtrack/v1/*.proto into the
build tree (build/client/python/, the CMake target uavtrack_python_stubs)
and never committed: that directory must be on PYTHONPATH.
"""

try:
    from uavtrack.v1 import detector_config_pb2, perception_service_pb2, perception_service_pb2_grpc, tracker_config_pb2
except ImportError as error:  # pragma: no cover - depends on the environment
    raise ImportError(
        "uavtrack_client needs the generated stubs (the package uavtrack.v1): build them with "
        "`cmake --build build --target uavtrack_python_stubs` and put build/client/python on PYTHONPATH "
        f"(client/python/README.md); {error}") from error

__all__ = ["detector_config_pb2", "perception_service_pb2", "perception_service_pb2_grpc", "tracker_config_pb2"]
