cmake_minimum_required(VERSION 3.10)
project(tbnpb_test)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Every whole-graph test in rostest/; CONFIGURE_DEPENDS makes the build notice a new file.
  file(GLOB tbnpb_graph_tests RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS rostest/*.test)
  list(SORT tbnpb_graph_tests)
  foreach(t ${tbnpb_graph_tests})
    add_rostest(${t})
  endforeach()
endif()
