cmake_minimum_required(VERSION 3.10)
project(tbnpb_test)

find_package(catkin REQUIRED)
catkin_package()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(rostest/robot_model.test)
  add_rostest(rostest/demo_graph.test)
endif()
