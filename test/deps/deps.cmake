# Dependency declarations against use (issue 18): package.xml's rosdep keys, CMake's
# find_package calls, and every command README.md and docs/ show (its Debian package in
# scripts/install_deps.sh, its --help). No ROS master. Included from CMakeLists.txt inside
# if(CATKIN_ENABLE_TESTING).
# run_tests.py runs the COMMAND through the shell: one string.
catkin_run_tests_target(deps check deps-check.xml
  COMMAND "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/deps/deps_check.py --src ${CMAKE_CURRENT_SOURCE_DIR} --bin ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME} --evo-venv ${CMAKE_BINARY_DIR}/evo-venv --xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/deps-check.xml"
  DEPENDENCIES ${EDGELOC_TOOLS})
