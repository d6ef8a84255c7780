cmake_minimum_required(VERSION 3.10)
project(tbnpb_musashi)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp sensor_msgs trajectory_msgs diagnostic_updater tbnpb_msgs tbnpb_common)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED lcm)
pkg_check_modules(URDFDOM REQUIRED urdfdom)
# the muscle routes' joint frames through the shared URDF kinematics (KDL)
find_package(tbnpb_kinematics REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_musashi_muscles tbnpb_musashi_lcm
  CATKIN_DEPENDS ${ROS_DEPS} tbnpb_kinematics
  DEPENDS EIGEN3)

# The MusashiLarm's robot side, what the robot would run as much as the simulator:
#   libtbnpb_musashi_muscles   the nominal muscle routes and the joint-muscle mapping (Eigen, KDL; no ROS, no ODE)
#   libtbnpb_musashi_lcm       the bridge without ROS: safe LCM decoding, state checks, the linear
#                              trajectory, its options
#   musashi_muscle_conversion  the mapping as a service
#   musashi_bridge             JointTrajectory -> LCM muscle commands, LCM muscle states -> ROS
#   musashi_conversion_bench   calls/s of the service through ROS, and the in-process mapping
add_library(tbnpb_musashi_muscles src/muscles.cpp)
target_include_directories(tbnpb_musashi_muscles PUBLIC include)
target_include_directories(tbnpb_musashi_muscles SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${tbnpb_kinematics_INCLUDE_DIRS})
target_link_libraries(tbnpb_musashi_muscles PUBLIC ${tbnpb_kinematics_LIBRARIES})
target_compile_options(tbnpb_musashi_muscles PRIVATE -Wall -Wextra)

add_library(tbnpb_musashi_lcm src/lcm_codec.cpp src/bridge_options.cpp)
target_include_directories(tbnpb_musashi_lcm PUBLIC include)
# the generated tbnpb_lcm headers are in the devel include space (catkin_INCLUDE_DIRS)
target_include_directories(tbnpb_musashi_lcm SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})
target_compile_options(tbnpb_musashi_lcm PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_musashi_lcm ${catkin_EXPORTED_TARGETS})

add_executable(musashi_bridge src/musashi_bridge_node.cpp)
target_include_directories(musashi_bridge SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS}
                           ${URDFDOM_INCLUDE_DIRS})
target_link_libraries(musashi_bridge tbnpb_musashi_lcm ${catkin_LIBRARIES} ${LCM_LIBRARIES} ${URDFDOM_LIBRARIES})
target_compile_options(musashi_bridge PRIVATE -Wall -Wextra)
add_dependencies(musashi_bridge ${catkin_EXPORTED_TARGETS})

add_executable(musashi_muscle_conversion src/musashi_muscle_conversion_node.cpp)
target_include_directories(musashi_muscle_conversion SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(musashi_muscle_conversion tbnpb_musashi_muscles ${catkin_LIBRARIES})
target_compile_options(musashi_muscle_conversion PRIVATE -Wall -Wextra)
add_dependencies(musashi_muscle_conversion ${catkin_EXPORTED_TARGETS})

add_executable(musashi_conversion_bench bench/musashi_conversion_bench.cpp)
target_include_directories(musashi_conversion_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(musashi_conversion_bench tbnpb_musashi_muscles ${catkin_LIBRARIES})
target_compile_options(musashi_conversion_bench PRIVATE -Wall -Wextra)
add_dependencies(musashi_conversion_bench ${catkin_EXPORTED_TARGETS})

install(TARGETS tbnpb_musashi_muscles tbnpb_musashi_lcm musashi_bridge musashi_muscle_conversion musashi_conversion_bench
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_musashi_lcm_test test/lcm_codec_test.cpp test/bridge_options_test.cpp)
  target_link_libraries(tbnpb_musashi_lcm_test tbnpb_musashi_lcm)
  target_compile_options(tbnpb_musashi_lcm_test PRIVATE -Wall -Wextra)
  add_dependencies(tbnpb_musashi_lcm_test ${catkin_EXPORTED_TARGETS})
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
endif()
