# How scripts/run_tests.sh runs the tests side by side: catkin registers every run_tests target
# with ctest too, and run_tests.sh runs them with `ctest -j <2 x cores>`. Each test takes
# PROCESSORS slots of that budget, two slots a core:
#   - tests that compute as fast as they can (gtests, the offline replays, the bad-input and
#     dependency suites): 2 slots, a whole core each, so that they never take CPU from a rostest
#     beyond the cores there are;
#   - the rostests that replay a bag in real time through the nodelet stack (rosbag play -r 2):
#     1 slot. Measured on the 2-core machine: such a run uses a third to a half of one core (the
#     short run: 10 s of CPU in 29 s, launch included; a fault run's nodelet manager 6 s in 24 s).
# So on 2 cores at most 4 rostests, or 2 beside one computing test, or 2 computing tests run at
# once. COST orders them (longest first, seconds measured on the 2-core machine): the long
# replays start first and the short tests fill in. Every rostest starts its own ROS master on a
# port the kernel picks (rostest without --reuse-master: rosmaster's Master(port=0)) and hands
# it to its nodes, so side-by-side rostests never meet. Included last from CMakeLists.txt.
get_property(_edgeloc_tests DIRECTORY PROPERTY TESTS)
set(_edgeloc_cost
  # rostests (s, each at -r 2; the test node's time plus the launch)
  rostest_stack_hallway_people 92 rostest_stack_rectangle 68 rostest_stack_surveyed 68
  rostest_mapping 40 rostest_stack_kidnap 39 rostest_stack_unknown_start 38
  rostest_fault_looped 28 rostest_stack_unknown_start_sweep 28 rostest_fault_late_cameras 27
  rostest_fault_late_tf 22 rostest_fault_inf_odom 22 rostest_fault_nan_initialpose 22
  rostest_fault_dead_camera 22 rostest_stack_short 22 rostest_stack_short_realistic 22
  rostest_stack_office_short 22 rostest_live_tuning 13 rostest_live_tuning_localization 5
  rostest_map_size 3
  # computing tests
  bad_inputs_suite 118 deps_check 33 gtest_core_tests 25 gtest_calibration_tests 24
  offline_hallway_people 15 offline_hallway_surveyed_s1 15 offline_hallway_surveyed_s2 15
  offline_mapping 14 gtest_sim_tests 9 offline_kidnap 6 offline_short 4 offline_short_realistic 4
  roslaunch-check_launch 3 offline_office_short 3 gtest_ros_tests 3)
foreach(_t ${_edgeloc_tests})
  string(REGEX REPLACE "^_ctest_${PROJECT_NAME}_" "" _short "${_t}")
  if(_short MATCHES "^rostest_")
    set(_slots 1)
  else()
    set(_slots 2)
  endif()
  set(_cost 1)
  list(FIND _edgeloc_cost ${_short} _i)
  if(_i GREATER -1)
    math(EXPR _i "${_i} + 1")
    list(GET _edgeloc_cost ${_i} _cost)
  endif()
  set_tests_properties(${_t} PROPERTIES PROCESSORS ${_slots} COST ${_cost})
endforeach()
