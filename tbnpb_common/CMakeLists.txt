cmake_minimum_required(VERSION 3.10)
project(tbnpb_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp diagnostic_updater tbnpb_msgs)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})

# src/tbnpb_common: goal_client, diagnostics_reader, lock_step (Python).
catkin_python_setup()

# include/tbnpb_common:
#   lock_step.h        the graph's side of lock step (header only, roscpp): the layer (LockStep's
#                      subscriptions and goals, PassOnPublisher, HandOff) over LockStepAcker
#   lock_step_gate.h   the simulator's side, without ROS: LockStepGate
#   lock_step_link.h   the gate fed over ROS (/lock_step/ack), for the simulator nodes
#   input_stats.h      InputStats, the counter of what a node receives and refuses (header only)
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_lock_step_gate tbnpb_lock_step_link
  CATKIN_DEPENDS ${ROS_DEPS})

# The gate: the STL only.
add_library(tbnpb_lock_step_gate src/lock_step_gate.cpp)
target_include_directories(tbnpb_lock_step_gate PUBLIC include)
target_compile_options(tbnpb_lock_step_gate PRIVATE -Wall -Wextra)

add_library(tbnpb_lock_step_link src/lock_step_link.cpp)
target_include_directories(tbnpb_lock_step_link SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_lock_step_link PUBLIC tbnpb_lock_step_gate ${catkin_LIBRARIES})
target_compile_options(tbnpb_lock_step_link PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_lock_step_link ${catkin_EXPORTED_TARGETS})

install(TARGETS tbnpb_lock_step_gate tbnpb_lock_step_link
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_lock_step_gate_test test/lock_step_gate_test.cpp)
  target_link_libraries(tbnpb_lock_step_gate_test tbnpb_lock_step_gate)
  target_compile_options(tbnpb_lock_step_gate_test PRIVATE -Wall -Wextra)
  # the graph's side, without a master (the acknowledgements go to a recorder)
  catkin_add_gtest(tbnpb_lock_step_test test/lock_step_test.cpp)
  target_include_directories(tbnpb_lock_step_test PRIVATE include)
  target_include_directories(tbnpb_lock_step_test SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(tbnpb_lock_step_test ${catkin_LIBRARIES})
  target_compile_options(tbnpb_lock_step_test PRIVATE -Wall -Wextra)
  add_dependencies(tbnpb_lock_step_test ${catkin_EXPORTED_TARGETS})
  catkin_run_tests_target("pytest" lock_step "pytest-lock_step.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/test/test_lock_step.py \
--junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-lock_step.xml")
endif()
