cmake_minimum_required(VERSION 3.10)
project(tbnpb_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp rosbag dynamic_reconfigure tf2 tf2_msgs tf2_ros tf2_geometry_msgs geometry_msgs
             sensor_msgs trajectory_msgs visualization_msgs std_srvs diagnostic_updater tbnpb_msgs tbnpb_common tbnpb_core)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)
# Eigen runs its large matrix products (training batches) on OpenMP threads.
find_package(OpenMP REQUIRED)
# make_kinematic_dataset: the PR2 from the URDF through the shared kinematics (KDL), found by rospack
find_package(tbnpb_kinematics REQUIRED)
find_package(roslib REQUIRED)

# libtbnpb_core's users see Eigen's alignment as the core was built with (tbnpb_core's CFG_EXTRAS);
# the node and the tools are built for the core's instruction set too (AVX2 + FMA where the CPU
# has them: the same rounding as the core's own code).
set(TBNPB_CORE_FLAGS -Wall -Wextra ${tbnpb_core_SIMD_FLAGS})

catkin_python_setup()
generate_dynamic_reconfigure_options(cfg/Updater.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_learning_ros
  CATKIN_DEPENDS ${ROS_DEPS})

# The ROS side: bag I/O, plots, the learning node and its parts, and the command-line tools.
add_library(tbnpb_learning_ros src/bag_io.cpp src/plot.cpp src/learning_node.cpp src/learning_options.cpp
                               src/online_update.cpp src/estimation_services.cpp src/learning_outputs.cpp
                               src/tip_markers.cpp src/learning_diagnostics.cpp)
target_include_directories(tbnpb_learning_ros PUBLIC include)
target_include_directories(tbnpb_learning_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tbnpb_learning_ros ${catkin_LIBRARIES} ${OpenCV_LIBS})
target_compile_options(tbnpb_learning_ros PRIVATE ${TBNPB_CORE_FLAGS})
add_dependencies(tbnpb_learning_ros ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_gencfg)

foreach(tool tbnpb_learning_node:learning_node_main train:train_main inspect:inspect_main
             make_kinematic_dataset:make_dataset_main)
  string(REPLACE ":" ";" pair ${tool})
  list(GET pair 0 exe)
  list(GET pair 1 src)
  add_executable(${exe} src/${src}.cpp)
  target_link_libraries(${exe} tbnpb_learning_ros)
  target_compile_options(${exe} PRIVATE ${TBNPB_CORE_FLAGS})
endforeach()

# The replay of a recorded bag through the node's pairing and updater (src/replay.cpp, no ROS)
# and its command-line shell `replay` (rosbag, tf2; no master).
add_library(tbnpb_replay src/replay.cpp)
target_include_directories(tbnpb_replay PUBLIC include)
target_link_libraries(tbnpb_replay PUBLIC ${tbnpb_core_LIBRARIES})
target_include_directories(tbnpb_replay SYSTEM PUBLIC ${tbnpb_core_INCLUDE_DIRS})
target_compile_options(tbnpb_replay PRIVATE ${TBNPB_CORE_FLAGS})
add_executable(tbnpb_replay_tool src/replay_main.cpp)
set_target_properties(tbnpb_replay_tool PROPERTIES OUTPUT_NAME replay)
target_include_directories(tbnpb_replay_tool SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(tbnpb_replay_tool tbnpb_replay ${catkin_LIBRARIES})
target_compile_options(tbnpb_replay_tool PRIVATE ${TBNPB_CORE_FLAGS})
add_dependencies(tbnpb_replay_tool ${catkin_EXPORTED_TARGETS} ${PROJECT_NAME}_gencfg)

# libtbnpb_kinematic_data: the kinematic dataset's arm from a URDF (tbnpb_kinematics), for
# make_kinematic_dataset; kept out of libtbnpb_core, which stays Eigen only.
add_library(tbnpb_kinematic_data src/urdf_duster_arm.cpp)
target_include_directories(tbnpb_kinematic_data SYSTEM PRIVATE ${tbnpb_kinematics_INCLUDE_DIRS})
target_include_directories(tbnpb_kinematic_data PUBLIC include)
target_include_directories(tbnpb_kinematic_data SYSTEM PUBLIC ${tbnpb_core_INCLUDE_DIRS})
target_link_libraries(tbnpb_kinematic_data PUBLIC ${tbnpb_core_LIBRARIES} PRIVATE ${tbnpb_kinematics_LIBRARIES})
target_compile_options(tbnpb_kinematic_data PRIVATE ${TBNPB_CORE_FLAGS})
target_include_directories(make_kinematic_dataset SYSTEM PRIVATE ${tbnpb_kinematics_INCLUDE_DIRS}
                           ${roslib_INCLUDE_DIRS})
target_link_libraries(make_kinematic_dataset tbnpb_kinematic_data ${tbnpb_kinematics_LIBRARIES} ${roslib_LIBRARIES})

# Benchmark support, not installed: the analytic PR2 as the dataset's arm (tbnpb_core's test
# support, header only, over tbnpb_kinematics' test oracle).
set(TBNPB_TEST_SUPPORT_INCLUDE ${tbnpb_core_SOURCE_PREFIX}/test/include ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)

# Benchmark (rosrun tbnpb_learning bench runs it beside the PyTorch reference).
add_executable(bench_core bench/bench_core.cpp)
target_link_libraries(bench_core ${tbnpb_core_LIBRARIES})
target_include_directories(bench_core SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
target_compile_options(bench_core PRIVATE ${TBNPB_CORE_FLAGS})

add_executable(schedule_study bench/schedule_study.cpp)
target_link_libraries(schedule_study ${tbnpb_core_LIBRARIES})
target_include_directories(schedule_study SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
target_compile_options(schedule_study PRIVATE ${TBNPB_CORE_FLAGS})

install(TARGETS tbnpb_learning_ros tbnpb_kinematic_data tbnpb_replay tbnpb_replay_tool tbnpb_learning_node train inspect
                make_kinematic_dataset bench_core schedule_study
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES bench/torch_reference.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
catkin_install_python(PROGRAMS scripts/bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The node's parameters, checked without a master.
  catkin_add_gtest(tbnpb_learning_options_test test/learning_options_test.cpp)
  target_link_libraries(tbnpb_learning_options_test tbnpb_learning_ros)
  target_compile_options(tbnpb_learning_options_test PRIVATE ${TBNPB_CORE_FLAGS})

  # The replay's core: the node's rules on recorded inputs, its files (no ROS).
  catkin_add_gtest(tbnpb_learning_replay_test test/replay_test.cpp)
  target_link_libraries(tbnpb_learning_replay_test tbnpb_replay)
  target_compile_options(tbnpb_learning_replay_test PRIVATE ${TBNPB_CORE_FLAGS})

  catkin_add_gtest(tbnpb_learning_bag_io_test test/bag_io_test.cpp)
  target_link_libraries(tbnpb_learning_bag_io_test tbnpb_learning_ros)
  target_include_directories(tbnpb_learning_bag_io_test SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
  target_compile_options(tbnpb_learning_bag_io_test PRIVATE ${TBNPB_CORE_FLAGS})

  # The dataset's arm from the URDF against the analytic PR2, and the MusashiLarm's through the
  # same rule (tbnpb_description: a test dependency).
  find_package(tbnpb_description REQUIRED)
  set(PR2_URDF ${tbnpb_description_SOURCE_PREFIX}/urdf/pr2_arm.urdf)
  catkin_add_gtest(tbnpb_learning_urdf_arm_test test/urdf_duster_arm_test.cpp)
  target_link_libraries(tbnpb_learning_urdf_arm_test tbnpb_kinematic_data ${tbnpb_kinematics_LIBRARIES})
  target_include_directories(tbnpb_learning_urdf_arm_test SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE}
                             ${tbnpb_kinematics_INCLUDE_DIRS})
  target_compile_options(tbnpb_learning_urdf_arm_test PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_learning_urdf_arm_test PRIVATE TBNPB_PR2_URDF="${PR2_URDF}"
                             TBNPB_MUSASHI_URDF="${tbnpb_description_SOURCE_PREFIX}/urdf/musashi_larm.urdf")

  # Test data built with the package's own tools: a kinematic-duster dataset (CSV and bag) and a
  # small model trained on it, for the node's rostest.
  set(TD ${PROJECT_BINARY_DIR}/test_data)
  add_custom_command(
    OUTPUT ${TD}/kinematic.csv ${TD}/kinematic.bag
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TD}
    COMMAND make_kinematic_dataset --urdf ${PR2_URDF} --out ${TD}/kinematic.csv --out ${TD}/kinematic.bag
            --per-state 150 --seed 3
    DEPENDS make_kinematic_dataset ${PR2_URDF})
  add_custom_command(
    OUTPUT ${TD}/small.tbnpb
    COMMAND train --data ${TD}/kinematic.bag --out ${TD}/small.tbnpb --epochs 400 --hidden-units 64 --hidden-layers 2
            --lr 3e-3 --quiet
    DEPENDS train ${TD}/kinematic.bag)
  add_custom_target(tbnpb_learning_test_data DEPENDS ${TD}/kinematic.csv ${TD}/small.tbnpb)
  add_dependencies(tests tbnpb_learning_test_data)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch USE_TEST_DEPENDENCIES)
  add_rostest(test/learning_node.test ARGS test_data:=${TD} DEPENDENCIES tbnpb_learning_test_data)
  add_rostest(test/learning_node_diagnostics.test ARGS test_data:=${TD} DEPENDENCIES tbnpb_learning_test_data)
  # A bag of the running node's inputs and outputs, replayed: the same p and estimates.
  add_rostest(test/replay.test ARGS test_data:=${TD} DEPENDENCIES tbnpb_learning_test_data tbnpb_replay_tool)

endif()
