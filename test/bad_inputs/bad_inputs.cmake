# The bad-input suite of the offline tools (issue 13): test/bad_inputs/bad_inputs.py writes its
# bad bags and files at test time (from a 30-frame simulated bag, never committed) and runs
# localize_bag, check_poses, evaluate, eval_perception and the calibration tools on them, and
# --help and an unknown option through every tool of src/tools; one JUnit case per kind of bad
# input, counted by scripts/test_summary.py.
# Included from CMakeLists.txt inside if(CATKIN_ENABLE_TESTING).
if(TARGET simulate AND TARGET localize_bag)
  set(_bi_bin ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
  set(_bi_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/bad_inputs-suite.xml)
  # Every tool: the suite checks --help and an unknown option of each (issue 18).
  set(_bi_tools ${EDGELOC_TOOLS})
  # run_tests.py runs the COMMAND through the shell: one string.
  catkin_run_tests_target(bad_inputs suite bad_inputs-suite.xml
    COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/bad_inputs/bad_inputs.py --bin ${_bi_bin} --src ${CMAKE_CURRENT_SOURCE_DIR} --work ${CMAKE_BINARY_DIR}/bad_inputs --xml ${_bi_xml}"
    DEPENDENCIES ${_bi_tools})
  add_dependencies(tests ${_bi_tools})
endif()
