cmake_minimum_required(VERSION 3.10)
project(tbnpb_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs actionlib_msgs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED lcm)
find_program(LCM_GEN lcm-gen REQUIRED)

# src/tbnpb_msgs: the grasp label (grasp_label.py), next to the generated msg and srv modules.
catkin_python_setup()

add_message_files(FILES GraspingState.msg GraspRequest.msg GraspState.msg LockStepAck.msg MuscleStates.msg ToolTipSample.msg)
add_service_files(FILES
  ApplyDisturbance.srv EstimateToolTip.srv GetModelInfo.srv JointToMuscle.srv
  MoveAndSettle.srv SetGraspState.srv SetParametricBias.srv UpdateGraspingState.srv)
add_action_files(FILES ReachToolTip.action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

# LCM types (package tbnpb_lcm): C++ headers into the devel include space (already on every
# dependent's include path through message generation), Python modules into the devel python
# space. Generated at build time, never committed.
set(LCM_TYPES muscle_command_t muscle_state_t)
set(LCM_CPP_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
set(LCM_PY_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
set(LCM_SOURCES "")
set(LCM_OUTPUTS "")
foreach(t ${LCM_TYPES})
  list(APPEND LCM_SOURCES ${PROJECT_SOURCE_DIR}/lcm/${t}.lcm)
  list(APPEND LCM_OUTPUTS ${LCM_CPP_DIR}/tbnpb_lcm/${t}.hpp ${LCM_PY_DIR}/tbnpb_lcm/${t}.py)
endforeach()
add_custom_command(
  OUTPUT ${LCM_OUTPUTS} ${LCM_PY_DIR}/tbnpb_lcm/__init__.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_CPP_DIR} ${LCM_PY_DIR}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${LCM_CPP_DIR} --python --ppath ${LCM_PY_DIR} ${LCM_SOURCES}
  DEPENDS ${LCM_SOURCES}
  COMMENT "Generating LCM types tbnpb_lcm (C++, Python)")
add_custom_target(${PROJECT_NAME}_lcm ALL DEPENDS ${LCM_OUTPUTS})
# Dependents that use ${catkin_EXPORTED_TARGETS} wait for the LCM headers too.
list(APPEND ${PROJECT_NAME}_EXPORTED_TARGETS ${PROJECT_NAME}_lcm)

# include/tbnpb_msgs/grasp_label.h: the format of the messages' grasp labels (l500_phi30), STL
# only (src/tbnpb_msgs/grasp_label.py in Python).
catkin_package(INCLUDE_DIRS include CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)

install(DIRECTORY ${LCM_CPP_DIR}/tbnpb_lcm DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(DIRECTORY ${LCM_PY_DIR}/tbnpb_lcm DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})
install(DIRECTORY lcm DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(catkin REQUIRED COMPONENTS roscpp actionlib message_generation std_msgs geometry_msgs
                                          actionlib_msgs)
  include_directories(${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})

  # C++ echo node: serves every service and action and echoes every message, so the Python
  # test checks that both generated sides agree over a real master.
  add_executable(${PROJECT_NAME}_echo_node test/echo_node.cpp)
  target_compile_options(${PROJECT_NAME}_echo_node PRIVATE -Wall -Wextra)
  add_dependencies(${PROJECT_NAME}_echo_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  target_link_libraries(${PROJECT_NAME}_echo_node ${catkin_LIBRARIES})
  add_rostest(test/roundtrip.test)

  # LCM: C++ encode/decode, a real publish/subscribe over udpm, and bytes shared with Python.
  catkin_add_gtest(${PROJECT_NAME}_lcm_test test/lcm_test.cpp)
  target_compile_options(${PROJECT_NAME}_lcm_test PRIVATE -Wall -Wextra)
  add_dependencies(${PROJECT_NAME}_lcm_test ${PROJECT_NAME}_lcm)
  target_link_libraries(${PROJECT_NAME}_lcm_test ${LCM_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_lcm_test PRIVATE TBNPB_MSGS_TEST_DIR="${PROJECT_SOURCE_DIR}/test")
  catkin_run_tests_target("pytest" lcm_types "pytest-lcm_types.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_lcm_types.py \
--junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-lcm_types.xml"
    DEPENDENCIES ${PROJECT_NAME}_lcm)

  # The grasp label: the C++ header and the Python module on one file of vectors.
  catkin_add_gtest(${PROJECT_NAME}_grasp_label_test test/grasp_label_test.cpp)
  target_compile_options(${PROJECT_NAME}_grasp_label_test PRIVATE -Wall -Wextra)
  target_include_directories(${PROJECT_NAME}_grasp_label_test PRIVATE include)
  target_compile_definitions(${PROJECT_NAME}_grasp_label_test PRIVATE TBNPB_MSGS_TEST_DIR="${PROJECT_SOURCE_DIR}/test")
  catkin_run_tests_target("pytest" grasp_label "pytest-grasp_label.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_grasp_label.py \
--junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-grasp_label.xml")
endif()
