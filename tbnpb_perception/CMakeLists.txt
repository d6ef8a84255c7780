cmake_minimum_required(VERSION 3.10)
project(tbnpb_perception)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(ROS_DEPS roscpp roslib nodelet nodelet_topic_tools pluginlib dynamic_reconfigure diagnostic_updater sensor_msgs
             geometry_msgs std_msgs visualization_msgs tf2 tf2_ros tf2_geometry_msgs pcl_conversions tbnpb_msgs tbnpb_common)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(PCL REQUIRED COMPONENTS common filters segmentation search kdtree)
find_package(Eigen3 REQUIRED)

set(PERCEPTION_FLAGS -Wall -Wextra)

generate_dynamic_reconfigure_options(cfg/ColorFilter.cfg cfg/EuclideanClustering.cfg cfg/ToolTipDetector.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_perception_core tbnpb_perception_nodelets
  CATKIN_DEPENDS ${ROS_DEPS}
  DEPENDS PCL EIGEN3)

# libtbnpb_perception_core: PCL, Eigen and the STL, no ROS. The colour filter, clustering, the fused detector,
# the PCL reference pipeline and the synthetic scenes for tests and the benchmark.
add_library(tbnpb_perception_core src/color_filter.cpp src/clustering.cpp src/tool_tip.cpp src/reference.cpp
                                  src/synthetic_scene.cpp)
target_include_directories(tbnpb_perception_core PUBLIC include)
target_include_directories(tbnpb_perception_core SYSTEM PUBLIC ${PCL_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})
target_compile_definitions(tbnpb_perception_core PUBLIC ${PCL_DEFINITIONS})
# Only the PCL libraries used (PCL_LIBRARIES would pull in VTK and Qt).
target_link_libraries(tbnpb_perception_core PUBLIC ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES} ${PCL_SEGMENTATION_LIBRARIES}
                                                   ${PCL_SEARCH_LIBRARIES} ${PCL_KDTREE_LIBRARIES})
target_compile_options(tbnpb_perception_core PRIVATE ${PERCEPTION_FLAGS})

# The ROS side: PointCloud2 views, tf output, the diagnostics and the four nodelets.
add_library(tbnpb_perception_nodelets src/ros/cloud_bridge.cpp src/ros/tip_output.cpp src/ros/input_diagnostics.cpp
                                      src/ros/color_filter_nodelet.cpp
                                      src/ros/euclidean_clustering_nodelet.cpp src/ros/tool_tip_centroid_nodelet.cpp
                                      src/ros/tool_tip_detector_nodelet.cpp)
target_include_directories(tbnpb_perception_nodelets SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_perception_nodelets tbnpb_perception_core ${catkin_LIBRARIES})
target_compile_options(tbnpb_perception_nodelets PRIVATE ${PERCEPTION_FLAGS})
add_dependencies(tbnpb_perception_nodelets ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_gencfg)

# A publisher of synthetic frames with their ground truth (tests, and trying the chain without a camera).
add_executable(synthetic_cloud_publisher src/ros/synthetic_cloud_publisher.cpp)
target_link_libraries(synthetic_cloud_publisher tbnpb_perception_nodelets)
target_compile_options(synthetic_cloud_publisher PRIVATE ${PERCEPTION_FLAGS})

# The colour calibration for a real cloth: its core (no ROS) and `rosrun tbnpb_perception calibrate_color`.
add_library(tbnpb_perception_calibration src/color_calibration.cpp)
target_link_libraries(tbnpb_perception_calibration PUBLIC tbnpb_perception_core)
target_compile_options(tbnpb_perception_calibration PRIVATE ${PERCEPTION_FLAGS})
add_executable(tbnpb_perception_calibrate_color src/ros/calibrate_color_main.cpp)
set_target_properties(tbnpb_perception_calibrate_color PROPERTIES OUTPUT_NAME calibrate_color)
target_link_libraries(tbnpb_perception_calibrate_color tbnpb_perception_calibration tbnpb_perception_nodelets)
target_compile_options(tbnpb_perception_calibrate_color PRIVATE ${PERCEPTION_FLAGS})

# Benchmark: rosrun tbnpb_perception bench (one JSON line). The target is named for the package (CMake target
# names are global to the workspace); the executable is plain `bench`.
add_executable(tbnpb_perception_bench bench/bench.cpp)
set_target_properties(tbnpb_perception_bench PROPERTIES OUTPUT_NAME bench)
target_link_libraries(tbnpb_perception_bench tbnpb_perception_core)
target_compile_options(tbnpb_perception_bench PRIVATE ${PERCEPTION_FLAGS})

install(TARGETS tbnpb_perception_core tbnpb_perception_nodelets synthetic_cloud_publisher tbnpb_perception_bench
                tbnpb_perception_calibration tbnpb_perception_calibrate_color
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch config rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
catkin_install_python(PROGRAMS scripts/tracking_error DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_perception_core_test test/core_test.cpp)
  target_link_libraries(tbnpb_perception_core_test tbnpb_perception_core)
  target_compile_options(tbnpb_perception_core_test PRIVATE ${PERCEPTION_FLAGS})

  catkin_add_gtest(tbnpb_perception_calibration_test test/calibration_test.cpp)
  target_link_libraries(tbnpb_perception_calibration_test tbnpb_perception_calibration)
  target_compile_options(tbnpb_perception_calibration_test PRIVATE ${PERCEPTION_FLAGS})
  target_compile_definitions(tbnpb_perception_calibration_test PRIVATE
                             TBNPB_PERCEPTION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

  catkin_add_gtest(tbnpb_perception_bridge_test test/bridge_test.cpp)
  target_link_libraries(tbnpb_perception_bridge_test tbnpb_perception_nodelets)
  target_compile_options(tbnpb_perception_bridge_test PRIVATE ${PERCEPTION_FLAGS})

  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
  # test/tool_tip_rate.test (the output rates) runs in launch_scripts/timing_tests
  add_rostest(test/tool_tip_perception.test DEPENDENCIES synthetic_cloud_publisher tbnpb_perception_nodelets)
  add_rostest(test/bad_input.test DEPENDENCIES tbnpb_perception_nodelets)
  # calibrate_color on the simulator (tbnpb_sim's pr2_sim, a test dependency)
  add_rostest(test/calibrate_color.test DEPENDENCIES tbnpb_perception_calibrate_color tbnpb_perception_nodelets)
endif()
