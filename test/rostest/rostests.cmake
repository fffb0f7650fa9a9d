# Rostests on simulated B21 bags. The bags are rendered at test-build time by the simulator (the
# `tests` target, which `make test` builds), never committed. Included from CMakeLists.txt
# inside if(CATKIN_ENABLE_TESTING).
set(EDGELOC_TEST_BAGS ${CMAKE_BINARY_DIR}/test_bags)
file(MAKE_DIRECTORY ${EDGELOC_TEST_BAGS})
set(EDGELOC_SIM ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/simulate)
set(EDGELOC_BAG_TARGETS)

# edgeloc_rostest(<name> <file.test> [ARGS args...] [DEPENDENCIES targets...]): add_rostest
# with a result name of its own (rostest-<name>.xml, ctest _ctest_edgeloc_rostest_<name>).
# add_rostest names the rostest wrapper result after the .test file and its arguments up to their
# first dot (a path in the arguments), so every registration of one .test file shared one
# rostest-*.xml, which run_tests.py deletes before each run: a test node that crashed or timed
# out left no failure behind once the next registration of its file had run, and run side by
# side (scripts/run_tests.sh) they would write one file at once.
function(edgeloc_rostest name file)
  cmake_parse_arguments(_rt "" "" "ARGS;DEPENDENCIES" ${ARGN})
  string(REPLACE ";" " " _rt_args "${_rt_ARGS}")
  set(cmd "${PYTHON_EXECUTABLE} /usr/bin/rostest --pkgdir=${PROJECT_SOURCE_DIR} --package=${PROJECT_NAME} --results-filename ${name}.xml --results-base-dir \"${CATKIN_TEST_RESULTS_DIR}\" ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${_rt_args}")
  catkin_run_tests_target(rostest ${name} rostest-${name}.xml COMMAND ${cmd}
    DEPENDENCIES ${_rt_DEPENDENCIES})
endfunction()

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
  edgeloc_test_bag(mmw4f_rectangle mmw4f rectangle_person)
  edgeloc_test_bag(mmw4f_kidnap mmw4f kidnap)
  edgeloc_test_bag(mmw4f_unknown_start_sweep mmw4f unknown_start_sweep)
  edgeloc_test_bag(office_l_short office_l short)
  edgeloc_test_bag(mmw4f_hallway_people mmw4f hallway_people)
  # The short run as a real B21 sees it (simulate --realistic, docs/simulator.md): shot and read
  # noise, auto-exposure, motion blur, vignetting, lens distortion recorded in camera_info,
  # left/right offset, trigger jitter, dropped images, a calibration error and odometry faults.
  edgeloc_test_bag(mmw4f_short_realistic mmw4f short --realistic)

  # Surveyed maps: the map as a real building plan gives it (1 cm survey noise, 5 % of the edges
  # missing, 5 % spurious ones), made from the world at test-build time by make_map.
  set(EDGELOC_TEST_MAPS ${CMAKE_BINARY_DIR}/test_maps)
  file(MAKE_DIRECTORY ${EDGELOC_TEST_MAPS})
  function(edgeloc_surveyed_map name site seed)
    set(out ${EDGELOC_TEST_MAPS}/${name}.yaml)
    add_custom_command(OUTPUT ${out}
      COMMAND ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME}/make_map
              --world ${CMAKE_CURRENT_SOURCE_DIR}/maps/${site}/world.yaml --out ${out}
              --survey-noise 0.01 --missing 0.05 --extra 0.05 --seed ${seed}
      DEPENDS make_map ${CMAKE_CURRENT_SOURCE_DIR}/maps/${site}/world.yaml
      COMMENT "Surveyed test map ${name} (${site}, seed ${seed})")
    add_custom_target(edgeloc_map_${name} DEPENDS ${out})
    add_dependencies(tests edgeloc_map_${name})
  endfunction()
  edgeloc_surveyed_map(mmw4f_surveyed_s1 mmw4f 1)
  edgeloc_surveyed_map(mmw4f_surveyed_s2 mmw4f 2)

  set(deps edgeloc_nodelets pose_checker_node)
  edgeloc_rostest(stack_short test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_short.bag
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_short)
  # The 14.5 m rectangle with a person (thesis Fig. 17), started at its known pose.
  edgeloc_rostest(stack_rectangle test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_rectangle.bag
    label:=rectangle initial_x:=11.1 initial_y:=0.65 max_position_error:=0.15 max_heading_error:=0.07
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_rectangle)
  edgeloc_rostest(stack_unknown_start test/rostest/stack_global.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_unknown_start.bag label:=unknown_start
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_unknown_start)
  # Unknown start mid-corridor with a full head sweep at a standstill: the first committed pose
  # (3.4 s into the sweep offline) and every one after it must be right.
  edgeloc_rostest(stack_unknown_start_sweep test/rostest/stack_global.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_unknown_start_sweep.bag
    label:=unknown_start_sweep settle_time:=0.0
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_unknown_start_sweep)
  # The kidnapping (maps/mmw4f/scenarios/kidnap.yaml): carried 2 m along the corridor without
  # odometry at t = 36 s, from an unknown start. Poses in [36 s, 39 s) are excused; every pose
  # after that must be right again (the localizer needs 1.8 s offline: ambiguous, with a covering
  # covariance, from 0.4 s; the switch must survive a map error, which takes a few views; the live
  # stack may drop frames: 3 s; see docs/localization.md).
  edgeloc_rostest(stack_kidnap test/rostest/stack_global.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_kidnap.bag
    label:=kidnap excuse_start:=36.0 excuse_duration:=3.0
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_kidnap)
  # The demo's 23 m hallway out and back with three people, odometry drifting 1.2 m: every pose
  # within 8 cm and 2 deg (issue targets) and its covariance.
  edgeloc_rostest(stack_hallway_people test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_hallway_people.bag
    label:=hallway_people max_position_error:=0.08 check_perception:=false
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_hallway_people)

  # The realistic short run through the nodelets: image_proc rectifies the distorted raw images
  # as on the robot; every pose within 5 cm and its covariance (the heading carries the 0.3 deg
  # head yaw error of the calibration).
  edgeloc_rostest(stack_short_realistic test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_short_realistic.bag
    label:=short_realistic max_position_error:=0.05 check_perception:=false
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_short_realistic)

  # The mapping run in the nodelet stack (issue 16, launch/mapping.launch): the short run through
  # EdgeStereo and the Mapping nodelet, ~save_map before and after it.
  edgeloc_rostest(mapping test/rostest/mapping.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_short.bag
    map_out:=${EDGELOC_TEST_BAGS}/mmw4f_short_learned.yaml
    DEPENDENCIES edgeloc_nodelets mapping_checker_node edgeloc_bag_mmw4f_short)

  # Live tuning (issue 18): max_depth changed with dynamic_reconfigure during the short run.
  edgeloc_rostest(live_tuning test/rostest/live_tuning.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_short.bag
    DEPENDENCIES edgeloc_nodelets live_tuning_node edgeloc_bag_mmw4f_short)

  # The rectangle through the nodelets on a surveyed map (issue "Localization integrity"): every
  # pose within 15 cm and its own covariance.
  edgeloc_rostest(stack_surveyed test/rostest/stack_surveyed.test ARGS bag:=${EDGELOC_TEST_BAGS}/mmw4f_rectangle.bag
    map:=${EDGELOC_TEST_MAPS}/mmw4f_surveyed_s1.yaml
    DEPENDENCIES ${deps} edgeloc_bag_mmw4f_rectangle edgeloc_map_mmw4f_surveyed_s1)

  # The second site through the nodelets: office_l's short run (known start), every pose and its
  # covariance (its perception figures are in docs/benchmarks.md; 85 % precision there).
  edgeloc_rostest(stack_office_short test/rostest/stack_short.test ARGS bag:=${EDGELOC_TEST_BAGS}/office_l_short.bag
    label:=office_short map:=${CMAKE_CURRENT_SOURCE_DIR}/maps/office_l/map.yaml initial_x:=1.0
    initial_y:=0.9 check_perception:=false
    DEPENDENCIES ${deps} edgeloc_bag_office_l_short)

  # Live faults (issue 13): fault bags written at test-build time from the rendered bags by
  # scripts/fault_bag.py (never committed), replayed through the nodelet stack by
  # stack_fault.test. Each checks every pose and its covariance, no pose more than 0.3 m off
  # with a sigma under 0.3 m (also while settling) and no non-finite map -> odom on /tf.
  set(EDGELOC_FAULT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/scripts/fault_bag.py)
  # edgeloc_fault_bag(<name> <base bag> <fault> [fault_bag.py options...])
  function(edgeloc_fault_bag name base fault)
    set(bag ${EDGELOC_TEST_BAGS}/${name}.bag)
    add_custom_command(OUTPUT ${bag}
      COMMAND /usr/bin/python3 ${EDGELOC_FAULT_SCRIPT} --in ${EDGELOC_TEST_BAGS}/${base}.bag
              --out ${bag} --fault ${fault} ${ARGN}
      DEPENDS ${EDGELOC_FAULT_SCRIPT} ${EDGELOC_TEST_BAGS}/${base}.bag
      COMMENT "Fault bag ${name} (${fault} on ${base})")
    add_custom_target(edgeloc_bag_${name} DEPENDS ${bag})
    # The base bag's render rule is pulled into this target by DEPENDS too; the target
    # dependency makes it run once, before (then it is up to date here), and a re-rendered base
    # bag rewrites the fault bag.
    add_dependencies(edgeloc_bag_${name} edgeloc_bag_${base})
    add_dependencies(tests edgeloc_bag_${name})
  endfunction()
  # edgeloc_fault_test(<fault>): stack_fault.test picks the fault's settings.
  function(edgeloc_fault_test fault)
    edgeloc_rostest(fault_${fault} test/rostest/stack_fault.test ARGS bag:=${EDGELOC_TEST_BAGS}/fault_${fault}.bag
      fault:=${fault} DEPENDENCIES ${deps} edgeloc_bag_fault_${fault})
  endfunction()
  # Cameras start 20 s after odometry while the robot drives 2.9 m (the issue's 3.1 m off with
  # sigma 2.6 cm): the launch-parameter pose is tied to the odometry of the stack's start.
  edgeloc_fault_bag(fault_late_cameras mmw4f_rectangle late_cameras --start 20 --end 34)
  edgeloc_fault_test(late_cameras)
  # The odometry tf starts 6 s late while the robot drives 0.8 m: the pose is widened by what
  # the robot may have driven (anchorInitialPose) and searched for, never applied tight.
  edgeloc_fault_bag(fault_late_tf mmw4f_short late_tf --start 6)
  edgeloc_fault_test(late_tf)
  # odom -> base_link with y = inf for 0.5 s (tf2 takes inf, not NaN).
  edgeloc_fault_bag(fault_inf_odom mmw4f_short inf_odom --start 8 --duration 0.5)
  edgeloc_fault_test(inf_odom)
  # /initialpose with a NaN position, orientation and covariance at 5, 6 and 7 s: refused.
  edgeloc_fault_bag(fault_nan_initialpose mmw4f_short nan_initialpose --start 5)
  edgeloc_fault_test(nan_initialpose)
  # The right camera silent for 4 s, then back.
  edgeloc_fault_bag(fault_dead_camera mmw4f_short dead_camera --start 8 --duration 4)
  edgeloc_fault_test(dead_camera)
  # A looped bag under sim time (rosbag play --loop over the first 25 s of the unknown start):
  # after the jump back the stack withdraws map -> odom, searches globally and relocalizes.
  edgeloc_fault_bag(fault_looped mmw4f_unknown_start none --end 25)
  edgeloc_fault_test(looped)

  # The Localization nodelet passes max_building_size to its map loader: a 600 m map loads
  # with max_building_size 1000 (no bag; a few seconds).
  edgeloc_rostest(map_size test/rostest/map_size.test DEPENDENCIES edgeloc_nodelets)

  # Live tuning of the Localization nodelet (issue 18): covariance_floor_xy changed with
  # dynamic_reconfigure while it tracks synthetic mature maps (no bag; about 10 s).
  edgeloc_rostest(live_tuning_localization test/rostest/live_tuning_localization.test
    DEPENDENCIES edgeloc_nodelets localization_tuning_node)

  # The offline runner (localize_bag, the nodelets' core objects) on the same bags, checked by
  # check_poses: the same PoseChecker as the rostests.
  set(EDGELOC_BIN ${CATKIN_DEVEL_PREFIX}/lib/${PROJECT_NAME})
  set(src ${CMAKE_CURRENT_SOURCE_DIR})
  set(loc_args --map ${src}/maps/mmw4f/map.yaml --calib ${src}/calib/b21 --params ${src}/launch/params)
  # edgeloc_offline_test(<name> <bag> [localize_bag args] -- [check_poses args])
  function(edgeloc_offline_test name bag)
    set(xml offline-${name}.xml)
    # run_tests.py runs each COMMAND word through the shell: one string.
    string(REPLACE ";" " " args "${loc_args};${ARGN}")
    catkin_run_tests_target(offline ${name} ${xml}
      COMMAND "${src}/scripts/offline_check.sh ${EDGELOC_BIN} ${EDGELOC_TEST_BAGS}/${bag}.bag ${EDGELOC_TEST_BAGS}/offline_${name}_result.bag ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/${xml} offline_${name} ${args}"
      DEPENDENCIES localize_bag check_poses edgeloc_bag_${bag})
  endfunction()
  edgeloc_offline_test(short mmw4f_short --initial 1.0,1.0,0
    --tum-out ${EDGELOC_TEST_BAGS}/mmw4f_short_offline -- --min-poses 20)
  edgeloc_offline_test(hallway_people mmw4f_hallway_people --initial 1.0,1.0,0 --
    --max-position-error 0.08 --min-poses 20)
  # The realistic short run (localize_bag rectifies the distorted raw images itself).
  edgeloc_offline_test(short_realistic mmw4f_short_realistic --initial 1.0,1.0,0 --
    --max-position-error 0.05 --min-poses 20)
  # The second site (L-shaped office corridor with a person), known start.
  edgeloc_offline_test(office_short office_l_short --map ${src}/maps/office_l/map.yaml
    --initial 1.0,0.9,0 -- --min-poses 20)
  edgeloc_offline_test(kidnap mmw4f_kidnap -- --settle-time 8 --excuse-start 36 --excuse-duration 3
    --max-position-error 0.15 --max-heading-error 0.05 --min-poses 10)
  # The hallway with people on two surveyed maps (seed 2 is the one where a look-alike place 3 m
  # ahead explains the views better for 2 s): every pose within 15 cm and its covariance.
  edgeloc_offline_test(hallway_surveyed_s1 mmw4f_hallway_people --initial 1.0,1.0,0
    --map ${EDGELOC_TEST_MAPS}/mmw4f_surveyed_s1.yaml -- --max-position-error 0.15 --min-poses 20)
  edgeloc_offline_test(hallway_surveyed_s2 mmw4f_hallway_people --initial 1.0,1.0,0
    --map ${EDGELOC_TEST_MAPS}/mmw4f_surveyed_s2.yaml -- --max-position-error 0.15 --min-poses 20)

  # The mapping run (issue 16, scripts/mapping_check.sh): the plan's walls through map_to_plan and
  # plan_to_map, build_map on the hallway with people, map_quality against the world, then the
  # short run (another seed, person and head motion) localized on the learned map.
  catkin_run_tests_target(offline mapping mapping.xml
    COMMAND "${src}/scripts/mapping_check.sh ${EDGELOC_BIN} ${src} ${CMAKE_BINARY_DIR}/mapping_check ${EDGELOC_TEST_BAGS}/mmw4f_hallway_people.bag ${EDGELOC_TEST_BAGS}/mmw4f_short.bag ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/mapping.xml"
    DEPENDENCIES build_map map_quality map_to_plan plan_to_map localize_bag check_poses
      edgeloc_bag_mmw4f_hallway_people edgeloc_bag_mmw4f_short)
endif()

# roslaunch's check of every shipped launch file (and the parameter files they load).
find_package(roslaunch REQUIRED)
# Arguments without defaults (replay.launch's bag) are left unset for the check.
roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES IGNORE_UNSET_ARGS)
roslaunch_add_file_check(test/rostest USE_TEST_DEPENDENCIES IGNORE_UNSET_ARGS)
