cmake_minimum_required(VERSION 3.10)
project(tbnpb_test)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # The whole-graph tests' model: a small stage-1 model collected on the simulator and trained
  # with the stack's own tools (launch_scripts/train_models --small, about two minutes), built
  # with the tests into build/test_models/.
  set(TM ${CMAKE_BINARY_DIR}/test_models)
  add_custom_command(
    OUTPUT ${TM}/stage1.tbnpb
    COMMAND ${CMAKE_COMMAND} -E env TBNPB_DATA=${TM} TBNPB_MODELS=${TM} ${CMAKE_SOURCE_DIR}/launch_scripts/train_models
            --small --force
    DEPENDS pr2_sim train tbnpb_msgs_generate_messages_py ${CMAKE_SOURCE_DIR}/launch_scripts/train_models
            ${CMAKE_SOURCE_DIR}/launch_scripts/recipe.sh
            ${CMAKE_SOURCE_DIR}/launch_scripts/scripts/collect_data
    COMMENT "whole-graph test model: collecting on the simulator and training (about two minutes)")
  add_custom_target(tbnpb_test_graph_model DEPENDS ${TM}/stage1.tbnpb)
  add_dependencies(tests tbnpb_test_graph_model)

  # Every whole-graph test in rostest/; CONFIGURE_DEPENDS makes the build notice a new file.
  file(GLOB tbnpb_graph_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS rostest/*.test)
  list(SORT tbnpb_graph_tests)
  foreach(t ${tbnpb_graph_tests})
    add_rostest(${t})
  endforeach()
endif()
