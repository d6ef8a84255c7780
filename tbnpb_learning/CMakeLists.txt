cmake_minimum_required(VERSION 3.10)
project(tbnpb_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(ROS_DEPS roscpp rosbag actionlib dynamic_reconfigure tf2 tf2_msgs tf2_ros tf2_geometry_msgs geometry_msgs
             sensor_msgs trajectory_msgs visualization_msgs std_srvs diagnostic_updater tbnpb_msgs)
find_package(catkin REQUIRED COMPONENTS ${ROS_DEPS})
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)
# Eigen runs its large matrix products (training batches) on OpenMP threads.
find_package(OpenMP REQUIRED)
# make_kinematic_dataset: the PR2 from the URDF through the shared kinematics (KDL), found by rospack
find_package(tbnpb_kinematics REQUIRED)
find_package(roslib REQUIRED)

# The network's GEMMs are the hot path of training, the online update and control: build the
# core with AVX2 + FMA when this machine has them. x86-64-v3 measured faster here than
# -march=native with AVX-512 (Eigen's float GEMM: ~44 vs ~31 GMAC/s on a 300x300 product).
# Eigen objects cross between the core and code built without these flags (the nodes, other
# packages): EIGEN_MAX_ALIGN_BYTES=16 keeps fixed-size layouts the same, and
# EIGEN_MALLOC_ALREADY_ALIGNED=0 makes every translation unit allocate and free Eigen's heap
# memory the same way (with AVX, Eigen would otherwise mix its own aligned allocator with
# plain malloc/free across the boundary).
option(TBNPB_SIMD "build the TBNPB core for AVX2 + FMA when the CPU has them" ON)
set(TBNPB_CORE_FLAGS -Wall -Wextra)
if(TBNPB_SIMD AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo _cpuinfo)
  if(_cpuinfo MATCHES " avx2 " AND _cpuinfo MATCHES " fma ")
    list(APPEND TBNPB_CORE_FLAGS -march=x86-64-v3)
    message(STATUS "tbnpb_learning: core built with -march=x86-64-v3 (AVX2, FMA)")
  endif()
endif()
set(TBNPB_EIGEN_DEFS EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)

catkin_python_setup()
generate_dynamic_reconfigure_options(cfg/Updater.cfg)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_core tbnpb_learning_ros
  CATKIN_DEPENDS ${ROS_DEPS}
  DEPENDS EIGEN3
  CFG_EXTRAS tbnpb_learning-extras.cmake)

set(CORE_SOURCES src/mlp.cpp src/model.cpp src/model_io.cpp src/dataset.cpp src/trainer.cpp src/updater.cpp
                 src/pb_sgd.cpp src/panel_gemm.cpp src/pca.cpp src/kinematic_duster.cpp src/tip_pairing.cpp
                 src/state_file.cpp)

# The online update's AVX-512 kernel: one translation unit built with -mavx512f whatever the
# machine, called only when the CPU has AVX-512F (checked at run time), so the library still
# builds and runs on any x86-64.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx512f TBNPB_COMPILER_HAS_AVX512F)
if(TBNPB_COMPILER_HAS_AVX512F AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND CORE_SOURCES src/panel_gemm_avx512.cpp)
  set_source_files_properties(src/panel_gemm_avx512.cpp PROPERTIES COMPILE_FLAGS "-mavx512f -mfma")
  set_source_files_properties(src/panel_gemm.cpp PROPERTIES COMPILE_DEFINITIONS TBNPB_PANEL_GEMM_AVX512)
  message(STATUS "tbnpb_learning: AVX-512 panel kernel compiled in (used when the CPU has AVX-512F)")
endif()

# libtbnpb_core: Eigen and the STL only, no ROS.
add_library(tbnpb_core ${CORE_SOURCES})
target_include_directories(tbnpb_core PUBLIC include)
target_include_directories(tbnpb_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${tbnpb_msgs_INCLUDE_DIRS})
target_compile_options(tbnpb_core PRIVATE ${TBNPB_CORE_FLAGS})
target_compile_definitions(tbnpb_core PUBLIC ${TBNPB_EIGEN_DEFS})
target_link_libraries(tbnpb_core PUBLIC OpenMP::OpenMP_CXX)

# The ROS side: bag I/O, plots, the learning node and the command-line tools.
add_library(tbnpb_learning_ros src/bag_io.cpp src/plot.cpp src/learning_node.cpp)
target_include_directories(tbnpb_learning_ros SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tbnpb_learning_ros tbnpb_core ${catkin_LIBRARIES} ${OpenCV_LIBS})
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
target_link_libraries(tbnpb_replay PUBLIC tbnpb_core)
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
target_link_libraries(tbnpb_kinematic_data PUBLIC tbnpb_core PRIVATE ${tbnpb_kinematics_LIBRARIES})
target_compile_options(tbnpb_kinematic_data PRIVATE ${TBNPB_CORE_FLAGS})
target_include_directories(make_kinematic_dataset SYSTEM PRIVATE ${tbnpb_kinematics_INCLUDE_DIRS}
                           ${roslib_INCLUDE_DIRS})
target_link_libraries(make_kinematic_dataset tbnpb_kinematic_data ${tbnpb_kinematics_LIBRARIES} ${roslib_LIBRARIES})

# Test and benchmark support, not installed: the analytic PR2 as the dataset's arm (header only,
# over tbnpb_kinematics' test oracle).
set(TBNPB_TEST_SUPPORT_INCLUDE ${PROJECT_SOURCE_DIR}/test/include ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)

# Benchmark (rosrun tbnpb_learning bench runs it beside the PyTorch reference).
add_executable(bench_core bench/bench_core.cpp)
target_link_libraries(bench_core tbnpb_core)
target_include_directories(bench_core SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
target_compile_options(bench_core PRIVATE ${TBNPB_CORE_FLAGS})

add_executable(schedule_study bench/schedule_study.cpp)
target_link_libraries(schedule_study tbnpb_core)
target_include_directories(schedule_study SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
target_compile_options(schedule_study PRIVATE ${TBNPB_CORE_FLAGS})

install(TARGETS tbnpb_core tbnpb_learning_ros tbnpb_kinematic_data tbnpb_replay tbnpb_replay_tool tbnpb_learning_node train inspect
                make_kinematic_dataset bench_core schedule_study
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES bench/torch_reference.py DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/bench)
catkin_install_python(PROGRAMS scripts/bench DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The same core in float64, for gradient checks against finite differences.
  add_library(tbnpb_core_f64 STATIC EXCLUDE_FROM_ALL ${CORE_SOURCES})
  target_include_directories(tbnpb_core_f64 PUBLIC include)
  target_include_directories(tbnpb_core_f64 SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${tbnpb_msgs_INCLUDE_DIRS})
  target_compile_options(tbnpb_core_f64 PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_core_f64 PUBLIC TBNPB_CORE_DOUBLE ${TBNPB_EIGEN_DEFS})
  target_link_libraries(tbnpb_core_f64 PUBLIC OpenMP::OpenMP_CXX)

  catkin_add_gtest(tbnpb_core_gradient_test test/gradient_test.cpp)
  target_link_libraries(tbnpb_core_gradient_test tbnpb_core_f64)
  target_compile_options(tbnpb_core_gradient_test PRIVATE ${TBNPB_CORE_FLAGS})

  catkin_add_gtest(tbnpb_core_test test/core_test.cpp test/model_io_test.cpp test/dataset_test.cpp
                   test/updater_test.cpp)
  target_link_libraries(tbnpb_core_test tbnpb_core)
  target_include_directories(tbnpb_core_test SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
  target_compile_options(tbnpb_core_test PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_core_test PRIVATE TBNPB_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")

  # The learning node's ROS-free parts: tip/command pairing and the state file.
  catkin_add_gtest(tbnpb_learning_node_core_test test/node_core_test.cpp)
  target_link_libraries(tbnpb_learning_node_core_test tbnpb_core)
  target_compile_options(tbnpb_learning_node_core_test PRIVATE ${TBNPB_CORE_FLAGS})

  # The replay's core: the node's rules on recorded inputs, its files (no ROS).
  catkin_add_gtest(tbnpb_learning_replay_test test/replay_test.cpp)
  target_link_libraries(tbnpb_learning_replay_test tbnpb_replay)
  target_compile_options(tbnpb_learning_replay_test PRIVATE ${TBNPB_CORE_FLAGS})

  catkin_add_gtest(tbnpb_learning_bag_io_test test/bag_io_test.cpp)
  target_link_libraries(tbnpb_learning_bag_io_test tbnpb_learning_ros)
  target_include_directories(tbnpb_learning_bag_io_test SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE})
  target_compile_options(tbnpb_learning_bag_io_test PRIVATE ${TBNPB_CORE_FLAGS})

  # The dataset's arm from the URDF against the analytic PR2 (tbnpb_sim's URDF: a test dependency).
  find_package(tbnpb_sim REQUIRED)
  set(PR2_URDF ${tbnpb_sim_SOURCE_PREFIX}/urdf/pr2_arm.urdf)
  catkin_add_gtest(tbnpb_learning_urdf_arm_test test/urdf_duster_arm_test.cpp)
  target_link_libraries(tbnpb_learning_urdf_arm_test tbnpb_kinematic_data ${tbnpb_kinematics_LIBRARIES})
  target_include_directories(tbnpb_learning_urdf_arm_test SYSTEM PRIVATE ${TBNPB_TEST_SUPPORT_INCLUDE}
                             ${tbnpb_kinematics_INCLUDE_DIRS})
  target_compile_options(tbnpb_learning_urdf_arm_test PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_learning_urdf_arm_test PRIVATE TBNPB_PR2_URDF="${PR2_URDF}")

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

  catkin_add_gtest(tbnpb_core_training_test test/training_test.cpp)
  target_link_libraries(tbnpb_core_training_test tbnpb_core)
  target_compile_options(tbnpb_core_training_test PRIVATE ${TBNPB_CORE_FLAGS})
endif()
