cmake_minimum_required(VERSION 3.10)
project(tbnpb_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp rosgraph_msgs sensor_msgs trajectory_msgs geometry_msgs std_msgs std_srvs visualization_msgs
             diagnostic_updater tbnpb_msgs tbnpb_common tbnpb_musashi)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(Eigen3 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED ode)
pkg_check_modules(URDFDOM REQUIRED urdfdom)
pkg_check_modules(LCM REQUIRED lcm)
# the shared URDF kinematics (KDL), ROS-free: linked into the core without catkin's ROS libraries
find_package(tbnpb_kinematics REQUIRED)
# The robots' URDFs for the bench and the gtests (the launch files find them by rospack).
find_package(tbnpb_description REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_sim_core
  CATKIN_DEPENDS ${ROS_DEPS} tbnpb_kinematics
  DEPENDS EIGEN3)

# libtbnpb_sim_core: robot model (urdfdom, its kinematics through tbnpb_kinematics), ODE duster, ray-cast
# depth camera (and its thread), the simulators' one API (simulation.h), the PR2 simulator, the MusashiLarm
# (muscles, joint-muscle mapping, ODE arm). No ROS (kdl_parser, under tbnpb_kinematics, links rosconsole,
# not roscpp).
add_library(tbnpb_sim_core src/robot_model.cpp src/duster.cpp src/camera.cpp src/camera_thread.cpp src/pr2_sim.cpp
                           src/scene.cpp src/musashi_sim.cpp)
target_include_directories(tbnpb_sim_core PUBLIC include)
target_include_directories(tbnpb_sim_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${ODE_INCLUDE_DIRS} ${URDFDOM_INCLUDE_DIRS}
                           ${tbnpb_kinematics_INCLUDE_DIRS} ${tbnpb_msgs_INCLUDE_DIRS} ${tbnpb_musashi_INCLUDE_DIRS})
# tbnpb_musashi's libraries: the nominal muscle routes and mapping, the LCM codec (both without ROS)
target_link_libraries(tbnpb_sim_core PUBLIC ${ODE_LIBRARIES} ${URDFDOM_LIBRARIES} ${tbnpb_kinematics_LIBRARIES}
                      ${tbnpb_musashi_LIBRARIES} OpenMP::OpenMP_CXX)
target_compile_options(tbnpb_sim_core PRIVATE -Wall -Wextra)

# libtbnpb_sim_ros: the simulator nodes' ROS side: SimNode (the one node over the simulators' API: loop,
# pacing, publishing, lock step through tbnpb_common's LockStepLink, services, diagnostics), the
# simulators' configurations from parameters, the conversions (grasp, cloud, tool and muscle markers).
add_library(tbnpb_sim_ros src/sim_node.cpp src/sim_params.cpp src/sim_ros.cpp)
target_include_directories(tbnpb_sim_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_sim_ros PUBLIC tbnpb_sim_core ${catkin_LIBRARIES})
target_compile_options(tbnpb_sim_ros PRIVATE -Wall -Wextra)
add_dependencies(tbnpb_sim_ros ${catkin_EXPORTED_TARGETS})

add_executable(pr2_sim src/pr2_sim_node.cpp)
target_include_directories(pr2_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(pr2_sim tbnpb_sim_ros ${catkin_LIBRARIES})
target_compile_options(pr2_sim PRIVATE -Wall -Wextra)
add_dependencies(pr2_sim ${catkin_EXPORTED_TARGETS})

# musashi_sim: the MusashiLarm simulator; its muscles speak LCM only, as the real robot's boards do.
add_executable(musashi_sim src/musashi_sim_node.cpp)
target_include_directories(musashi_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS} ${LCM_INCLUDE_DIRS})
target_link_libraries(musashi_sim tbnpb_sim_ros ${catkin_LIBRARIES} ${LCM_LIBRARIES})
target_compile_options(musashi_sim PRIVATE -Wall -Wextra)
add_dependencies(musashi_sim ${catkin_EXPORTED_TARGETS})

# musashi_geometric_sim: the MusashiLarm's geometric simulator (stage 1 of the method): KDL and a rigid stick.
add_executable(musashi_geometric_sim src/musashi_geometric_sim_node.cpp)
target_include_directories(musashi_geometric_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(musashi_geometric_sim tbnpb_sim_ros ${catkin_LIBRARIES})
target_compile_options(musashi_geometric_sim PRIVATE -Wall -Wextra)
add_dependencies(musashi_geometric_sim ${catkin_EXPORTED_TARGETS})


add_executable(bench bench/bench_sim.cpp)
target_link_libraries(bench tbnpb_sim_core)
target_compile_options(bench PRIVATE -Wall -Wextra)
target_compile_definitions(bench PRIVATE TBNPB_SIM_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf"
                                         TBNPB_MUSASHI_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf")

install(TARGETS tbnpb_sim_core tbnpb_sim_ros pr2_sim musashi_sim musashi_geometric_sim bench
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(tbnpb_sim_test test/sim_test.cpp test/settle_test.cpp test/real_profile_test.cpp test/camera_thread_test.cpp)
  target_link_libraries(tbnpb_sim_test tbnpb_sim_core)
  target_include_directories(tbnpb_sim_test SYSTEM PRIVATE ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)
  target_compile_options(tbnpb_sim_test PRIVATE -Wall -Wextra)
  target_compile_definitions(tbnpb_sim_test PRIVATE TBNPB_SIM_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf")
  catkin_add_gtest(tbnpb_sim_musashi_test test/musashi_test.cpp)
  target_link_libraries(tbnpb_sim_musashi_test tbnpb_sim_core)
  target_compile_options(tbnpb_sim_musashi_test PRIVATE -Wall -Wextra)
  target_compile_definitions(tbnpb_sim_musashi_test PRIVATE
                             TBNPB_MUSASHI_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf")
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  add_rostest(test/pr2_sim.test)
  add_rostest(test/pr2_sim_diagnostics.test)
  add_rostest(test/pr2_sim_fast.test)
  # The MusashiLarm's graph on simulated time, headless: the simulator behind tbnpb_musashi's
  # conversion and bridge; bad input and a restart; diagnostics; lock step.
  add_rostest(test/musashi_graph.test DEPENDENCIES musashi_sim)
  add_rostest(test/musashi_diagnostics.test DEPENDENCIES musashi_sim musashi_geometric_sim)
  add_rostest(test/musashi_lock_step.test DEPENDENCIES musashi_sim)
endif()
