# Rostests on simulated B21 bags. The bags are rendered at test-build time by the simulator
# (`make tests`), never committed. Included from CMakeLists.txt inside if(CATKIN_ENABLE_TESTING).
set(EDGELOC_TEST_BAGS ${CMAKE_BINARY_DIR}/test_bags)
file(MAKE_DIRECTORY ${EDGELOC_TEST_BAGS})
set(EDGELOC_SIM ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/simulate)
set(EDGELOC_BAG_TARGETS)

# edgeloc_test_bag(<name> <site> <scenario> [extra simulate args...])
function(edgeloc_test_bag name site scenario)
  set(bag ${EDGELOC_TEST_BAGS}/${name}.bag)
  set(scen ${CMAKE_CURRENT_SOURCE_DIR}/maps/${site}/scenarios/${scenario}.yaml)
  add_custom_command(OUTPUT ${bag}
    COMMAND ${EDGELOC_SIM} --world ${CMAKE_CURRENT_SOURCE_DIR}/maps/${site}/world.yaml
            --scenario ${scen} --calib ${CMAKE_CURRENT_SOURCE_DIR}/calib/b21 --out ${bag} --quiet ${ARGN}
    DEPENDS simulate ${scen} ${CMAKE_CURRENT_SOURCE_DIR}/maps/${site}/world.yaml
    COMMENT "Simulating test bag ${name} (${site}/${scenario})")
  add_custom_target(edgeloc_bag_${name} DEPENDS ${bag})
  add_dependencies(tests edgeloc_bag_${name})
endfunction()

if(TARGET simulate)
  edgeloc_test_bag(mmw4f_short mmw4f short)
  edgeloc_test_bag(mmw4f_unknown_start mmw4f unknown_start)
  edgeloc_test_bag(mmw4f_kidnap mmw4f kidnap)

  set(deps edgeloc_nodelets pose_checker_node perception_checker_node)
  add_rostest(test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_short.bag
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_short)
  add_rostest(test/rostest/stack_global.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_unknown_start.bag
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_unknown_start)
  add_rostest(test/rostest/stack_global.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_kidnap.bag settle_time:=3.0
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_kidnap)
endif()

# roslaunch's check of every shipped launch file (and the parameter files they load).
find_package(roslaunch REQUIRED)
roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
