cmake_minimum_required(VERSION 3.10)
project(launch_scripts)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/arm_motion scripts/collect_data scripts/demo_recorder scripts/duster_task
                      scripts/experiment scripts/leave_one_grasp_out scripts/real_sources scripts/same_seed scripts/merge_samples scripts/rviz_screenshot
                      scripts/state_display scripts/test_operator scripts/robot_workflow scripts/lock_step_profile
                      DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/musashi_bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch rviz config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS setup demo test lint bench train_models experiments_all env.sh DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES debian-packages.txt recipe.sh DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  # Python unit tests (pytest, JUnit results counted by catkin_test_results).
  foreach(t test_package_list test_robot_model test_junit test_collection test_timeseries test_recipe test_pb_map test_files
            test_state_display test_perception_offset test_real_sources test_p_vs_w_reasons
            test_robot_arm test_lock_step_profile)
    catkin_run_tests_target("pytest" ${t} "pytest-${t}.xml"
      COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/${t}.py \
--junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-${t}.xml")
  endforeach()

  # Lint of the whole repository: clang-format and flake8, one result each.
  foreach(tool clang_format flake8)
    catkin_run_tests_target("lint" ${tool} "lint-${tool}.xml"
      COMMAND "${PROJECT_SOURCE_DIR}/lint --junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME} ${tool}")
  endforeach()
endif()
