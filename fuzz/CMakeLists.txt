# libFuzzer targets, one per input surface the service exposes:
#   scan_decoder    lib/wire's DecodeScan / EncodeScan
#   config_loader   lib/config's ParseProto into Detector/TrackerConfig, then
#                   the libraries' resolution and validation
#   process_stream  one Process stream of a real in-process server
#   livox_packet    lib/livox's Mid-360 packet decoder and frame assembler
# Every build compiles each target's source with fuzz/replay_main.cc into
# <name>_replay and replays fuzz/corpus/<name>/ and fuzz/regressions/<name>/
# as a test, so a crash once found stays a test in the normal (gcc) suite.
# With UAVTRACK_FUZZ (clang; the flags are set in the top-level
# CMakeLists.txt) each is also a libFuzzer binary <name>_fuzzer, with a 30 s
# run as a test. fuzz/README.md has the details and the figures.

# (lvx2_file: lib/livox's LVX2 reader, a whole file from memory.)
set(UAVTRACK_FUZZ_TARGETS scan_decoder config_loader process_stream livox_packet lvx2_file ros1_bag ros2_cdr
    mcap_reader)
set(uavtrack_fuzz_deps_mcap_reader uavtrack_mcap)
set(uavtrack_fuzz_deps_ros2_cdr uavtrack_rosmsg)
set(uavtrack_fuzz_deps_ros1_bag uavtrack_rosbag)
set(uavtrack_fuzz_deps_lvx2_file uavtrack_livox)
set(uavtrack_fuzz_deps_scan_decoder uavtrack_wire)
set(uavtrack_fuzz_deps_config_loader uavtrack_config uavtrack_detect uavtrack_track)
set(uavtrack_fuzz_deps_process_stream uavtrack_service uavtrack_wire uavtrack_service_proto)
set(uavtrack_fuzz_deps_livox_packet uavtrack_livox)

foreach(name IN LISTS UAVTRACK_FUZZ_TARGETS)
  set(source ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cc)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})

  add_executable(${name}_replay ${source} replay_main.cc)
  target_link_libraries(${name}_replay PRIVATE ${uavtrack_fuzz_deps_${name}} uavtrack_warnings)
  if(UAVTRACK_BUILD_TESTS)
    add_test(NAME fuzz_${name}_replay COMMAND ${name}_replay ${corpus} ${regressions})
    set_tests_properties(fuzz_${name}_replay PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()

  if(UAVTRACK_FUZZ)
    add_executable(${name}_fuzzer ${source})
    target_link_libraries(${name}_fuzzer PRIVATE ${uavtrack_fuzz_deps_${name}} uavtrack_warnings)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
    if(UAVTRACK_BUILD_TESTS)
      # New inputs go to a working corpus in the build tree; the checked-in
      # seeds and regressions are only read.
      set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
      set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
      file(MAKE_DIRECTORY ${work} ${artifacts})
      set(dict)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
        set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
      endif()
      add_test(NAME fuzz_${name}_30s
               COMMAND ${name}_fuzzer -max_total_time=30 -timeout=25 -rss_limit_mb=4096
                       -print_final_stats=1 -artifact_prefix=${artifacts}/ ${dict}
                       ${work} ${corpus} ${regressions})
      set_tests_properties(fuzz_${name}_30s PROPERTIES LABELS fuzz TIMEOUT 180)
    endif()
  endif()
endforeach()
