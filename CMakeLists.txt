cmake_minimum_required(VERSION 3.16)
project(edgeloc CXX)

# edgeloc is one catkin package at the repository root. The work is done by a ROS-free core
# (edgeloc_core, edgeloc_sim); the ROS side (edgeloc_ros, edgeloc_nodelets, tools) are thin shells.
#
# Source files are picked up by directory convention so that each component lives in its own files:
#   src/core/**.cpp        -> edgeloc_core       (OpenCV, Eigen, MRPT, yaml-cpp; never ROS)
#   src/core/calibration/  -> edgeloc_calib      (core + ViSP; calibration/cli.cpp is in the core)
#   src/sim/*.cpp          -> edgeloc_sim        (core + MRPT opengl; never ROS)
#   src/ros/*.cpp          -> edgeloc_ros        (conversions, parameter loading, bag I/O)
#   src/nodelets/*.cpp     -> edgeloc_nodelets   (thin nodelet shells)
#   src/tools/<name>.cpp   -> executable <name>  (linked to all of the above; most of them through
#                             libedgeloc_tools, see below)
#   src/tools/common/*.cpp -> edgeloc_cli        (the tools' argument parser and --json output; never ROS)
#   test/core/<x>_test.cpp -> gtest programs calibration_tests (calibration_*), sim_tests (sim_*)
#                             and core_tests (the others), linked to edgeloc_core, edgeloc_sim,
#                             edgeloc_cli (no ROS)
#   test/ros/<x>_test.cpp  -> gtest program ros_tests, linked to the ROS side

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-Wall -Wextra)
# Links with binutils' ld.gold instead of ld.bfd (make test's time, issue 14): a tool's link
# against ROS, OpenCV and MRPT takes 0.14 s of CPU instead of 0.8 s, and make test links about
# 85 executables and libraries (docs/benchmarks.md, "`make test` time"). gold comes with
# binutils (build-essential); EDGELOC_GOLD=OFF links with the compiler's default linker.
option(EDGELOC_GOLD "Link with ld.gold when the compiler is gcc and gold is there" ON)
if(EDGELOC_GOLD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=gold EDGELOC_HAVE_GOLD)
  if(EDGELOC_HAVE_GOLD)
    add_link_options(-fuse-ld=gold)
  endif()
endif()

# ---------------------------------------------------------------------------------------------
# Hardening (issue 13): AddressSanitizer + UndefinedBehaviorSanitizer over every target of this
# package (`make test-sanitize` configures build-asan with it; docs/hardening.md). Any UBSan
# report aborts (-fno-sanitize-recover), so a test that triggers one fails.
option(EDGELOC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(EDGELOC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  # UBSan reports a misaligned member call inside MRPT's header CTexturedPlane.h (its destructor,
  # inlined here, on a plane made by CTexturedPlane::Create(); docs/hardening.md): not checked in
  # this one file until that is understood.
  set_source_files_properties(src/sim/renderer.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=alignment)
endif()
# libFuzzer targets (test/fuzz/*_fuzzer.cpp, `make fuzz` configures build-fuzz with clang 14):
# every target of the package is built with coverage instrumentation and ASan + UBSan.
option(EDGELOC_FUZZ "Build the libFuzzer targets of test/fuzz (clang only)" OFF)
if(EDGELOC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EDGELOC_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# ---------------------------------------------------------------------------------------------

set(EDGELOC_ROS_DEPS
  roscpp nodelet pluginlib std_msgs std_srvs geometry_msgs sensor_msgs nav_msgs visualization_msgs
  diagnostic_msgs tf2 tf2_msgs tf2_ros tf2_eigen tf2_geometry_msgs cv_bridge image_transport message_filters
  camera_calibration_parsers rosbag dynamic_reconfigure)

find_package(catkin REQUIRED COMPONENTS ${EDGELOC_ROS_DEPS} message_generation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d ximgproc highgui)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-opengl REQUIRED)
find_package(mrpt-ros1bridge REQUIRED)
find_package(VISP REQUIRED COMPONENTS visp_core visp_vision visp_blob visp_io)
find_package(Threads REQUIRED)

file(GLOB EDGELOC_MSGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/msg CONFIGURE_DEPENDS msg/*.msg)
file(GLOB EDGELOC_SRVS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/srv CONFIGURE_DEPENDS srv/*.srv)
add_message_files(FILES ${EDGELOC_MSGS})
if(EDGELOC_SRVS)
  add_service_files(FILES ${EDGELOC_SRVS})
endif()
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# Live tuning (docs/live_tuning.md): cfg/<Name>.cfg -> <edgeloc/NameConfig.h>.
file(GLOB EDGELOC_CFGS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS cfg/*.cfg)
generate_dynamic_reconfigure_options(${EDGELOC_CFGS})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES edgeloc_core edgeloc_calib edgeloc_ros
  CATKIN_DEPENDS ${EDGELOC_ROS_DEPS} message_runtime)

# ---------------------------------------------------------------------------------------------
# Precompiled headers (make test's time, issue 14): most of a clean build's CPU is gcc parsing the
# same external headers (ROS, rosbag, OpenCV, Eigen, MRPT, yaml-cpp) in every file, 10-12 s of a
# 20-30 s file. Each set below is compiled once, by the first target that asks for it, and
# reused by the others of the same kind (a shared library's -fPIC and an executable's -fPIE
# cannot share one). Only external headers: a change to an edgeloc header rebuilds no more than
# before. The files still include what they use (EDGELOC_PCH=OFF builds them without).
option(EDGELOC_PCH "Precompiled external headers for every target" ON)
set(EDGELOC_PCH_STD <algorithm> <cmath> <cstdio> <filesystem> <fstream> <functional> <iomanip>
  <limits> <map> <memory> <random> <set> <sstream> <stdexcept> <string> <vector>)
set(EDGELOC_PCH_CORE ${EDGELOC_PCH_STD} <Eigen/Core> <Eigen/Geometry> <Eigen/LU> <Eigen/Eigenvalues>
  <opencv2/core.hpp> <opencv2/imgproc.hpp> <yaml-cpp/yaml.h> <mrpt/maps/COccupancyGridMap2D.h>)
set(EDGELOC_PCH_ROS ${EDGELOC_PCH_CORE} <ros/ros.h> <rosbag/bag.h> <rosbag/view.h>
  <sensor_msgs/Image.h> <sensor_msgs/CameraInfo.h> <sensor_msgs/JointState.h>
  <geometry_msgs/PoseStamped.h> <geometry_msgs/PoseWithCovarianceStamped.h>
  <geometry_msgs/TransformStamped.h> <nav_msgs/Odometry.h> <nav_msgs/OccupancyGrid.h>
  <tf2_msgs/TFMessage.h> <tf2/buffer_core.h> <tf2_ros/buffer.h> <visualization_msgs/MarkerArray.h>
  <diagnostic_msgs/DiagnosticArray.h>)
set(EDGELOC_PCH_TEST <gtest/gtest.h> <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>
  <mrpt/maps/COccupancyGridMap2D.h> <algorithm> <cmath> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <random> <sstream> <string> <vector>)
set(EDGELOC_PCH_NODELET ${EDGELOC_PCH_ROS} <nodelet/nodelet.h> <pluginlib/class_list_macros.hpp>
  <tf2_ros/transform_listener.h> <tf2_ros/message_filter.h> <message_filters/subscriber.h>
  <image_transport/image_transport.h> <cv_bridge/cv_bridge.h>)
# edgeloc_pch(<target> <set> <kind>): the target uses the precompiled header of <set> built for
# targets of <kind> (lib or exe), building it if it is the first.
# A shared library's <target>_EXPORTS define (unused here) would make gcc refuse another
# library's header ("not used because `edgeloc_core_EXPORTS' not defined"): libraries get none.
function(edgeloc_pch target set kind)
  if(NOT EDGELOC_PCH)
    return()
  endif()
  if(kind STREQUAL "lib")
    set_target_properties(${target} PROPERTIES DEFINE_SYMBOL "")
  endif()
  get_property(first GLOBAL PROPERTY EDGELOC_PCH_FIRST_${set}_${kind})
  if(first)
    target_precompile_headers(${target} REUSE_FROM ${first})
  else()
    target_precompile_headers(${target} PRIVATE ${EDGELOC_PCH_${set}})
    set_property(GLOBAL PROPERTY EDGELOC_PCH_FIRST_${set}_${kind} ${target})
  endif()
endfunction()
# Unity builds (make test's time, issue 14): a library's or test program's files are compiled in
# batches, each batch in one compiler run, which then does the work on the headers and templates
# they share once (docs/benchmarks.md, "`make test` time"). The files of one target share an
# anonymous namespace in a batch, so their file-local helpers need names of their own.
# EDGELOC_UNITY=OFF compiles every file on its own (a change to one file then recompiles that
# file only, not its batch).
option(EDGELOC_UNITY "Compile the libraries and test programs in unity batches" ON)
set(EDGELOC_UNITY_BATCH 20 CACHE STRING "Source files per unity batch of a library")
set(EDGELOC_UNITY_TEST_BATCH 20 CACHE STRING "Test files per unity batch of a test program")
# edgeloc_unity(<target> [<batch size>])
function(edgeloc_unity target)
  set(batch ${EDGELOC_UNITY_BATCH})
  if(ARGC GREATER 1)
    set(batch ${ARGV1})
  endif()
  if(EDGELOC_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
    # gcc takes a file a batch includes for a header, and a class of it with a member of a
    # file-local type (renderer.cpp's Impl) for one that other files could see.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
endfunction()
# ---------------------------------------------------------------------------------------------
# ROS-free core. No catkin include directory or library is given to these targets: a ROS header
# in core code is caught by test/core/ros_free_test.cpp, and nothing ROS is ever linked.
file(GLOB_RECURSE EDGELOC_CORE_SRCS CONFIGURE_DEPENDS src/core/*.cpp)
# The calibration suite (src/core/calibration, ViSP's hand-eye and pose estimation) is a library
# of its own, edgeloc_calib, linked by the calibration tools and tests only: ViSP and what it
# loads cost every process that links it 0.2 s of CPU at start-up (measured: an empty main()
# linked to visp_core/vision/io), and nothing but calibration uses it. Its command-line helpers
# (calibration/cli.cpp) are used across the core and stay in it.
file(GLOB EDGELOC_CALIB_SRCS CONFIGURE_DEPENDS src/core/calibration/*.cpp)
list(REMOVE_ITEM EDGELOC_CALIB_SRCS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/calibration/cli.cpp)
list(REMOVE_ITEM EDGELOC_CORE_SRCS ${EDGELOC_CALIB_SRCS})
add_library(edgeloc_core SHARED ${EDGELOC_CORE_SRCS})
target_include_directories(edgeloc_core PUBLIC include ${OpenCV_INCLUDE_DIRS})
target_link_libraries(edgeloc_core PUBLIC ${OpenCV_LIBS} Eigen3::Eigen yaml-cpp mrpt::maps
  Threads::Threads)
edgeloc_pch(edgeloc_core CORE lib)
edgeloc_unity(edgeloc_core)
add_library(edgeloc_calib SHARED ${EDGELOC_CALIB_SRCS})
target_include_directories(edgeloc_calib PUBLIC ${VISP_INCLUDE_DIRS})
target_link_libraries(edgeloc_calib PUBLIC edgeloc_core ${VISP_LIBRARIES})
edgeloc_pch(edgeloc_calib CORE lib)
edgeloc_unity(edgeloc_calib)
# edgeloc_uses_calib(<source> <var>): <var> is true when the file includes a calibration header
# (cli.h aside). edgeloc_link_calib(<target> <source>): links edgeloc_calib when it does.
function(edgeloc_uses_calib src var)
  file(READ ${src} _text)
  if(_text MATCHES "edgeloc/core/calibration/(benchmark|intrinsics|pattern|stereo|wheel_eye)\\.h")
    set(${var} TRUE PARENT_SCOPE)
  else()
    set(${var} FALSE PARENT_SCOPE)
  endif()
endfunction()
function(edgeloc_link_calib target src)
  edgeloc_uses_calib(${src} _calib)
  if(_calib)
    target_link_libraries(${target} edgeloc_calib)
  endif()
endfunction()

file(GLOB EDGELOC_SIM_SRCS CONFIGURE_DEPENDS src/sim/*.cpp)
if(EDGELOC_SIM_SRCS)
  add_library(edgeloc_sim SHARED ${EDGELOC_SIM_SRCS})
  target_link_libraries(edgeloc_sim PUBLIC edgeloc_core mrpt::opengl)
  edgeloc_pch(edgeloc_sim CORE lib)
  edgeloc_unity(edgeloc_sim)
  set(EDGELOC_SIM_LIB edgeloc_sim)
endif()

# ---------------------------------------------------------------------------------------------
# ROS side.
file(GLOB EDGELOC_ROS_SRCS CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(edgeloc_ros SHARED ${EDGELOC_ROS_SRCS})
target_include_directories(edgeloc_ros PUBLIC ${catkin_INCLUDE_DIRS} ${CATKIN_DEVEL_PREFIX}/include)
target_link_libraries(edgeloc_ros PUBLIC edgeloc_core ${catkin_LIBRARIES} mrpt::ros1bridge)
add_dependencies(edgeloc_ros ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)
edgeloc_pch(edgeloc_ros NODELET lib)
edgeloc_unity(edgeloc_ros)

file(GLOB EDGELOC_NODELET_SRCS CONFIGURE_DEPENDS src/nodelets/*.cpp)
if(EDGELOC_NODELET_SRCS)
  add_library(edgeloc_nodelets SHARED ${EDGELOC_NODELET_SRCS})
  target_link_libraries(edgeloc_nodelets PUBLIC edgeloc_ros)
  edgeloc_pch(edgeloc_nodelets NODELET lib)
  edgeloc_unity(edgeloc_nodelets)
endif()

# The tools' one command-line parser and their --json output, errors included
# (include/edgeloc/tools/cli.h): ROS-free; it takes only the JSON string escaper from the core.
add_library(edgeloc_cli STATIC src/tools/common/cli.cpp)
target_include_directories(edgeloc_cli PUBLIC include)
target_link_libraries(edgeloc_cli PUBLIC edgeloc_core)

# The tools (src/tools/<name>.cpp): each file's code is in namespace edgeloc_tool_<name>, with
# the entry point run(argc, argv); each tool's executable is a main() generated here that calls
# it. The ROS tools are compiled together into libedgeloc_tools in unity batches (make test's
# time, issue 14: on its own a tool's file took 2-16 s of CPU, docs/benchmarks.md). Three kinds
# stay with their executable: the calibration tools (ViSP's libraries cost every process that
# loads them 0.2 s of CPU), edge_stereo_pair (the core only, no ROS) and simulate (the test bags
# depend on it: a change to another tool must not render them again).
file(GLOB EDGELOC_TOOL_SRCS CONFIGURE_DEPENDS src/tools/*.cpp)
set(EDGELOC_TOOLS)
set(EDGELOC_TOOLS_LIB_SRCS)
set(EDGELOC_TOOLS_OWN_SRCS)
foreach(src ${EDGELOC_TOOL_SRCS})
  get_filename_component(name ${src} NAME_WE)
  list(APPEND EDGELOC_TOOLS ${name})
  edgeloc_uses_calib(${src} _calib)
  if(name MATCHES "^(edge_stereo_pair|simulate)$" OR _calib)
    list(APPEND EDGELOC_TOOLS_OWN_SRCS ${src})
  else()
    list(APPEND EDGELOC_TOOLS_LIB_SRCS ${src})
  endif()
endforeach()
add_library(edgeloc_tools SHARED ${EDGELOC_TOOLS_LIB_SRCS})
target_link_libraries(edgeloc_tools PUBLIC edgeloc_ros ${EDGELOC_SIM_LIB} edgeloc_cli)
edgeloc_pch(edgeloc_tools NODELET lib)
edgeloc_unity(edgeloc_tools 8)
# edgeloc_tool_main(<name> <sources...>): tool <name>'s executable, its generated main() and the
# given sources.
function(edgeloc_tool_main name)
  set(main ${CMAKE_BINARY_DIR}/tool_mains/${name}_main.cpp)
  file(CONFIGURE OUTPUT ${main} CONTENT "// Generated by CMakeLists.txt (edgeloc_tool_main): the \
entry point of src/tools/${name}.cpp.\nnamespace edgeloc_tool_${name} {\nint run(int argc, \
char** argv);\n}\nint main(int argc, char** argv) { return edgeloc_tool_${name}::run(argc, argv); }\n")
  add_executable(${name} ${main} ${ARGN})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
endfunction()
foreach(src ${EDGELOC_TOOLS_LIB_SRCS})
  get_filename_component(name ${src} NAME_WE)
  edgeloc_tool_main(${name})
  target_link_libraries(${name} edgeloc_tools)
endforeach()
foreach(src ${EDGELOC_TOOLS_OWN_SRCS})
  get_filename_component(name ${src} NAME_WE)
  edgeloc_tool_main(${name} ${src})
  if(name STREQUAL "edge_stereo_pair")
    target_link_libraries(${name} edgeloc_core edgeloc_cli)
  else()
    target_link_libraries(${name} edgeloc_ros ${EDGELOC_SIM_LIB} edgeloc_cli)
    edgeloc_link_calib(${name} ${src})
    edgeloc_pch(${name} ROS exe)
  endif()
endforeach()
# ---------------------------------------------------------------------------------------------

# Python helpers (plots, headless screenshots) are installed next to the tools for rosrun.
file(GLOB EDGELOC_SCRIPTS CONFIGURE_DEPENDS scripts/*.py)
foreach(script ${EDGELOC_SCRIPTS})
  get_filename_component(name ${script} NAME)
  configure_file(${script} ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/${name} COPYONLY)
endforeach()

# ---------------------------------------------------------------------------------------------
# Tests.
if(CATKIN_ENABLE_TESTING)
  # Real public data lives outside the repository (../shared/data); EDGELOC_DATA_DIR overrides it
  # at run time, the CMake variable at configure time.
  get_filename_component(EDGELOC_DEFAULT_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared/data ABSOLUTE)
  set(EDGELOC_DATA_DIR ${EDGELOC_DEFAULT_DATA_DIR} CACHE PATH "Real public test data (see README)")
  set(EDGELOC_TEST_DEFS EDGELOC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    EDGELOC_DATA_DIR_DEFAULT="${EDGELOC_DATA_DIR}")

  # The core tests share the TEST header set of edgeloc_pch (gtest, Eigen, OpenCV core, MRPT's
  # grid maps under the core headers, STL): about 3 s of CPU less per test file. The ROS tests
  # and rostest nodes use the tools' ROS set.

  # Each area's test files (test/core/calibration_*, test/core/sim_*, the other test/core files,
  # test/ros) make one gtest program, compiled in unity batches (edgeloc_unity): what several
  # files use is in test/core/test_util.h and sim_test_camera.h.
  add_custom_target(edgeloc_gtests)
  # edgeloc_test_program(<name> <pch set> LIBS <libraries...> SOURCES <files...>): one gtest
  # program of the given files (none: no program).
  function(edgeloc_test_program name pch)
    cmake_parse_arguments(_tp "" "" "LIBS;SOURCES" ${ARGN})
    if(NOT _tp_SOURCES)
      return()
    endif()
    catkin_add_gtest(${name} ${_tp_SOURCES} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} ${_tp_LIBS} gtest_main)
    target_compile_definitions(${name} PRIVATE ${EDGELOC_TEST_DEFS})
    edgeloc_pch(${name} ${pch} exe)
    foreach(src ${_tp_SOURCES})
      edgeloc_link_calib(${name} ${src})
    endforeach()
    edgeloc_unity(${name} ${EDGELOC_UNITY_TEST_BATCH})
    add_dependencies(edgeloc_gtests ${name})
  endfunction()
  set(_core_libs edgeloc_core ${EDGELOC_SIM_LIB} edgeloc_cli)
  file(GLOB _tests CONFIGURE_DEPENDS test/core/calibration_*_test.cpp)
  edgeloc_test_program(calibration_tests TEST LIBS ${_core_libs} SOURCES ${_tests})
  file(GLOB _tests CONFIGURE_DEPENDS test/core/sim_*_test.cpp)
  edgeloc_test_program(sim_tests TEST LIBS ${_core_libs} SOURCES ${_tests})
  file(GLOB _tests CONFIGURE_DEPENDS test/core/*_test.cpp)
  list(FILTER _tests EXCLUDE REGEX "/(calibration|sim)_[^/]*$")
  edgeloc_test_program(core_tests TEST LIBS ${_core_libs} SOURCES ${_tests})
  file(GLOB _tests CONFIGURE_DEPENDS test/ros/*_test.cpp)
  edgeloc_test_program(ros_tests ROS LIBS edgeloc_ros ${EDGELOC_SIM_LIB} SOURCES ${_tests})
  # stereo_pair_test.cpp runs the edge_stereo_pair tool itself.
  if(TARGET core_tests)
    add_dependencies(core_tests edge_stereo_pair)
    target_compile_definitions(core_tests PRIVATE
      EDGELOC_TOOL_DIR="${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}")
  endif()

  # rostest gtest nodes (test/rostest/<x>_node.cpp) and the .test files that use them.
  find_package(rostest REQUIRED)
  file(GLOB EDGELOC_ROSTEST_NODES CONFIGURE_DEPENDS test/rostest/*_node.cpp)
  foreach(src ${EDGELOC_ROSTEST_NODES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src})
    target_include_directories(${name} PRIVATE ${GTEST_INCLUDE_DIRS})
    target_link_libraries(${name} edgeloc_ros ${EDGELOC_SIM_LIB} ${GTEST_LIBRARIES})
    target_compile_definitions(${name} PRIVATE ${EDGELOC_TEST_DEFS})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
    add_dependencies(tests ${name})
    edgeloc_pch(${name} ROS exe)
  endforeach()
  include(test/rostest/rostests.cmake OPTIONAL)
endif()

# ---------------------------------------------------------------------------------------------
# Hardening (issue 13): the bad-input suite of the offline tools and calibration tools.
if(CATKIN_ENABLE_TESTING)
  include(test/bad_inputs/bad_inputs.cmake)
  # Issue 18: package.xml, install_deps.sh and the documented commands against what is used.
  include(test/deps/deps.cmake)
  include(test/trajectories/trajectories.cmake)
  # Last: slots and order of every test for the side-by-side run (scripts/run_tests.sh).
  include(test/schedule.cmake)
endif()
# Release builds the ROS-free core, the calibration and the simulator at -O3 (CMake's Release),
# where the time of a run goes: at -O2 everywhere a hallway replay took 6 % more CPU
# (localize_bag, 17.4 -> 18.6 s). Everything else (the ROS shells, the tools' main files, the
# tests) is built at -O2, which takes 10-25 % less compile time there (a nodelet file 33 -> 26 s)
# (docs/benchmarks.md, "`make test` time").
get_property(_edgeloc_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
foreach(_t ${_edgeloc_targets})
  get_target_property(_type ${_t} TYPE)
  if(_type MATCHES "^(EXECUTABLE|SHARED_LIBRARY|STATIC_LIBRARY)$" AND
     NOT _t MATCHES "^edgeloc_(core|calib|sim)$")
    target_compile_options(${_t} PRIVATE $<$<CONFIG:Release>:-O2>)
  endif()
endforeach()
# Hardening (issue 13): the libFuzzer targets, built by `make -C build-fuzz fuzzers` (see the
# EDGELOC_FUZZ option above and scripts/fuzz.sh). The parameter fuzzer compiles the two
# parameter-loading sources itself rather than all of edgeloc_ros.
if(EDGELOC_FUZZ)
  # Only the sources the fuzzers reach (the loaders, the localizer stack, the stereo step, the
  # scenario and its option types), as one static library: the instrumented build stays small.
  file(GLOB EDGELOC_FUZZ_SRCS CONFIGURE_DEPENDS src/core/*.cpp src/core/calibration/*.cpp)
  list(FILTER EDGELOC_FUZZ_SRCS EXCLUDE REGEX
    "/(evaluation|perception_eval|perception_output|pose_check|map_source|synthetic_corridor|wall_grid|benchmark|cli)\\.cpp$")
  add_library(edgeloc_fuzz_lib STATIC EXCLUDE_FROM_ALL ${EDGELOC_FUZZ_SRCS} src/sim/scenario.cpp
    src/sim/motion.cpp src/sim/odometry.cpp src/sim/people.cpp src/sim/renderer.cpp src/sim/sensor.cpp)
  target_include_directories(edgeloc_fuzz_lib PUBLIC include ${OpenCV_INCLUDE_DIRS}
    ${VISP_INCLUDE_DIRS})
  target_link_libraries(edgeloc_fuzz_lib PUBLIC ${OpenCV_LIBS} Eigen3::Eigen yaml-cpp mrpt::maps
    mrpt::opengl ${VISP_LIBRARIES} Threads::Threads)
  add_custom_target(fuzzers)
  file(GLOB EDGELOC_FUZZERS CONFIGURE_DEPENDS test/fuzz/*_fuzzer.cpp)
  foreach(src ${EDGELOC_FUZZERS})
    get_filename_component(name ${src} NAME_WE)
    if(name STREQUAL "param_fuzzer")
      add_executable(${name} EXCLUDE_FROM_ALL ${src} src/ros/param_reader.cpp src/ros/options.cpp)
      target_include_directories(${name} PRIVATE ${catkin_INCLUDE_DIRS})
      target_link_libraries(${name} edgeloc_fuzz_lib ${catkin_LIBRARIES})
    else()
      add_executable(${name} EXCLUDE_FROM_ALL ${src})
      target_link_libraries(${name} edgeloc_fuzz_lib)
    endif()
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(fuzzers ${name})
  endforeach()
endif()
# ---------------------------------------------------------------------------------------------
