# evaluate --tum-out against evo (issue 18, docs/trajectories.md): a synthetic run scored by both
# must give the same figures. Skipped (a JUnit skip) until `make evo` has installed evo into
# build/evo-venv. Included from CMakeLists.txt inside if(CATKIN_ENABLE_TESTING).
catkin_run_tests_target(trajectories evo trajectories-evo.xml
  COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/trajectories/evo_check.py --bin ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME} --evo-venv ${CMAKE_BINARY_DIR}/evo-venv --work ${CMAKE_BINARY_DIR}/evo_check --xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/trajectories-evo.xml"
  DEPENDENCIES evaluate)
