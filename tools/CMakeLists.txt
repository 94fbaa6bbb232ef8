# Command-line tools over the libraries; each one a thin main(). The target
# is tool_<name> (the libraries own the plain names), the binary is <name>.
function(uavtrack_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(tool_${name} ${ARG_SOURCES})
  set_target_properties(tool_${name} PROPERTIES OUTPUT_NAME ${name})
  target_include_directories(tool_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(tool_${name} PRIVATE ${ARG_DEPS} uavtrack_cli uavtrack_warnings)
endfunction()

uavtrack_tool(uavtrack_detect
  SOURCES uavtrack_detect.cc
  DEPS uavtrack_eval uavtrack_io uavtrack_input_flags uavtrack_detect uavtrack_config)

uavtrack_tool(uavtrack_simulate
  SOURCES uavtrack_simulate.cc
  DEPS uavtrack_sim uavtrack_io)
target_compile_definitions(tool_uavtrack_simulate PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

uavtrack_tool(uavtrack_inspect
  SOURCES uavtrack_inspect.cc
  DEPS uavtrack_io uavtrack_livox uavtrack_rosbag uavtrack_input)

uavtrack_tool(uavtrack_mot
  SOURCES uavtrack_mot.cc
  DEPS uavtrack_eval uavtrack_io)

uavtrack_tool(uavtrack_track
  SOURCES uavtrack_track.cc
  DEPS uavtrack_track uavtrack_eval uavtrack_io uavtrack_input_flags uavtrack_detect uavtrack_config uavtrack_viz)

uavtrack_tool(uavtrack_experiment
  SOURCES uavtrack_experiment.cc
  DEPS uavtrack_experiment uavtrack_report uavtrack_io uavtrack_track)
target_compile_definitions(tool_uavtrack_experiment PRIVATE UAVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
