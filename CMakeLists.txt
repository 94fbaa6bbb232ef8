# uavtrack: sparse-LiDAR multi-UAV detection and tracking as a gRPC service.
cmake_minimum_required(VERSION 3.25)

# C is enabled on purpose: Debian's PCL io pulls in VTK, whose CMake config
# needs the C language (FindMPI's MPI::MPI_C) even though no C is compiled here.
project(uavtrack VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAVTRACK_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UAVTRACK_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(UAVTRACK_WERROR "Treat compiler warnings as errors" OFF)
# The service and its clients only: no simulator, evaluation, experiments,
# offline tools, tests or benchmarks (a container image, a sensor host).
option(UAVTRACK_SERVICE_ONLY "Build only the server, the clients and the libraries they use" OFF)
if(UAVTRACK_SERVICE_ONLY)
  set(UAVTRACK_BUILD_TESTS OFF)
  set(UAVTRACK_BUILD_BENCHMARKS OFF)
endif()
# libFuzzer targets: needs clang (14) and libclang-rt-14-dev; see fuzz/README.md.
option(UAVTRACK_FUZZ "Build the libFuzzer targets (clang only)" OFF)
# With UAVTRACK_FUZZ every target is built for fuzzing: coverage hooks for
# libFuzzer plus ASan and UBSan (UB aborts, so libFuzzer reports it as a
# crash). Set here, before any target, so that the libraries the fuzzers call
# are instrumented too; fuzz/CMakeLists.txt links the fuzzers themselves.
if(UAVTRACK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "UAVTRACK_FUZZ=ON needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CC=clang-14 CXX=clang++-14 (scripts/fuzz does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Unity builds: the files of one library (or one test binary) include the same
# protobuf, gRPC, Eigen and gtest headers and instantiate the same templates;
# compiled as one translation unit they are parsed and instantiated once. This
# halves the CPU time of a full build (docs/performance.md). OFF compiles file
# by file, which is what checks that every file includes what it uses.
option(UAVTRACK_UNITY_BUILD "Compile each library and test binary as one translation unit" ON)
function(uavtrack_unity_build target)
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${UAVTRACK_UNITY_BUILD}
                                             UNITY_BUILD_MODE BATCH UNITY_BUILD_BATCH_SIZE 0)
endfunction()

# Warnings apply to our own targets only (system headers stay quiet).
add_library(uavtrack_warnings INTERFACE)
target_compile_options(uavtrack_warnings INTERFACE -Wall -Wextra)
if(UAVTRACK_WERROR)
  target_compile_options(uavtrack_warnings INTERFACE -Werror)
endif()
# Clang's thread-safety analysis checks the ABSL_GUARDED_BY / ABSL_*_LOCKS_*
# annotations (absl::Mutex is annotated; std::mutex is not). A finding is
# an error in every clang build (the fuzz build too), UAVTRACK_WERROR or
# not: -Werror=thread-safety covers the whole group (-attributes,
# -analysis, -precise, -reference).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(uavtrack_warnings INTERFACE -Wthread-safety -Werror=thread-safety)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(absl REQUIRED CONFIG)
find_package(Protobuf REQUIRED)
find_package(gRPC REQUIRED CONFIG)
# libpcap reads packet captures of the Mid-360's UDP stream (lib/livox).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
# MCAP chunks are zstd- or lz4-compressed (lib/mcap); a ROS 2 bag keeps its
# messages in sqlite3 (lib/rosbag).
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
# The HTTP listeners: the server's /metrics and the ground station's web map
# (lib/http has what both share).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# ROS 1 bags are read with Debian's librosbag-dev (lib/rosbag/ros1_store.cc).
# Its rosbag_storage.pc requires a pluginlib.pc that Debian does not ship,
# and rosbag/bag.h includes pluginlib (for bag encryption), whose headers
# and those of its dependencies sit one directory down (/usr/include/NAME/
# NAME/): all found by name here, into one target.
pkg_check_modules(ROSCPP_SERIALIZATION REQUIRED IMPORTED_TARGET roscpp_serialization)
pkg_check_modules(CONSOLE_BRIDGE REQUIRED IMPORTED_TARGET console_bridge)
pkg_check_modules(TINYXML2 REQUIRED IMPORTED_TARGET tinyxml2)
find_path(ROSBAG_STORAGE_INCLUDE_DIR rosbag/bag.h REQUIRED)
add_library(uavtrack_rosbag_storage INTERFACE)
target_include_directories(uavtrack_rosbag_storage SYSTEM INTERFACE ${ROSBAG_STORAGE_INCLUDE_DIR})
foreach(header pluginlib/class_loader.hpp class_loader/class_loader.hpp rcpputils/shared_library.hpp
               rcutils/logging_macros.h ament_index_cpp/get_resource.hpp)
  get_filename_component(part ${header} DIRECTORY)
  find_path(ROSBAG_${part}_INCLUDE_DIR ${header} PATH_SUFFIXES ${part} REQUIRED)
  target_include_directories(uavtrack_rosbag_storage SYSTEM INTERFACE ${ROSBAG_${part}_INCLUDE_DIR})
endforeach()
foreach(lib rosbag_storage class_loader rcpputils rcutils ament_index_cpp)
  find_library(ROSBAG_${lib}_LIBRARY ${lib} REQUIRED)
  target_link_libraries(uavtrack_rosbag_storage INTERFACE ${ROSBAG_${lib}_LIBRARY})
endforeach()
# bz2 chunks are decompressed by lib/rosbag itself (libbz2-dev).
find_package(BZip2 REQUIRED)
target_link_libraries(uavtrack_rosbag_storage INTERFACE
  PkgConfig::ROSCPP_SERIALIZATION PkgConfig::CONSOLE_BRIDGE PkgConfig::TINYXML2 BZip2::BZip2)
# Only the PCL components used: the libraries (and so the server) need
# common and filters (lib/detect/voxel_downsample.cc's VoxelGrid); the
# reference tests and benchmarks add io (tests/io) and search, kdtree and
# segmentation (tests/testing/pcl_reference.cc). io is what loads VTK's CMake
# config, so a build without tests or benchmarks (the image's) skips it.
set(uavtrack_pcl_components common filters)
if(UAVTRACK_BUILD_TESTS OR UAVTRACK_BUILD_BENCHMARKS)
  list(APPEND uavtrack_pcl_components io search kdtree segmentation)
endif()
find_package(PCL 1.12 REQUIRED COMPONENTS ${uavtrack_pcl_components})

add_subdirectory(proto)
add_subdirectory(lib)
if(NOT UAVTRACK_SERVICE_ONLY)
  add_subdirectory(tools)
endif()
add_subdirectory(server)
add_subdirectory(client)
# The Python client's stubs, generated at build time (client/python/README.md).
add_subdirectory(client/python)

# Reference implementations shared by the tests and the benchmarks.
if(UAVTRACK_BUILD_TESTS OR UAVTRACK_BUILD_BENCHMARKS)
  add_subdirectory(tests/testing)
endif()

if(UAVTRACK_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(UAVTRACK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
  add_subdirectory(bench)
endif()

# The fuzz targets' inputs replay as tests in every build; with UAVTRACK_FUZZ
# they are real libFuzzer binaries too.
add_subdirectory(fuzz)
