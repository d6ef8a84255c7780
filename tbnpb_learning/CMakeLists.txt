cmake_minimum_required(VERSION 3.10)
project(tbnpb_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS tbnpb_msgs)
find_package(Eigen3 REQUIRED)
# Eigen runs its large matrix products (training batches) on OpenMP threads.
find_package(OpenMP REQUIRED)

# The network's GEMMs are the hot path of training, the online update and control: build the
# core with AVX2 + FMA when this machine has them. x86-64-v3 measured faster here than
# -march=native with AVX-512 (Eigen's float GEMM: ~44 vs ~31 GMAC/s on a 300x300 product).
# EIGEN_MAX_ALIGN_BYTES=16 keeps Eigen's memory layout the same as in code built without these
# flags (PCL, the nodes), so objects can cross between them.
option(TBNPB_SIMD "build the TBNPB core for AVX2 + FMA when the CPU has them" ON)
set(TBNPB_CORE_FLAGS -Wall -Wextra)
if(TBNPB_SIMD AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo _cpuinfo)
  if(_cpuinfo MATCHES " avx2 " AND _cpuinfo MATCHES " fma ")
    list(APPEND TBNPB_CORE_FLAGS -march=x86-64-v3)
    message(STATUS "tbnpb_learning: core built with -march=x86-64-v3 (AVX2, FMA)")
  endif()
endif()
set(TBNPB_EIGEN_DEFS EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_core
  CATKIN_DEPENDS tbnpb_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS tbnpb_learning-extras.cmake)

set(CORE_SOURCES src/mlp.cpp src/model.cpp src/model_io.cpp src/dataset.cpp src/trainer.cpp src/updater.cpp
                 src/pca.cpp src/kinematic_duster.cpp)

# libtbnpb_core: Eigen and the STL only, no ROS.
add_library(tbnpb_core ${CORE_SOURCES})
target_include_directories(tbnpb_core PUBLIC include)
target_include_directories(tbnpb_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
target_compile_options(tbnpb_core PRIVATE ${TBNPB_CORE_FLAGS})
target_compile_definitions(tbnpb_core PUBLIC ${TBNPB_EIGEN_DEFS})
target_link_libraries(tbnpb_core PUBLIC OpenMP::OpenMP_CXX)

# Benchmark (rosrun tbnpb_learning bench runs it beside the PyTorch reference).
add_executable(bench_core bench/bench_core.cpp)
target_link_libraries(bench_core tbnpb_core)
target_compile_options(bench_core PRIVATE ${TBNPB_CORE_FLAGS})

add_executable(schedule_study bench/schedule_study.cpp)
target_link_libraries(schedule_study tbnpb_core)
target_compile_options(schedule_study PRIVATE ${TBNPB_CORE_FLAGS})

install(TARGETS tbnpb_core bench_core schedule_study
        RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The same core in float64, for gradient checks against finite differences.
  add_library(tbnpb_core_f64 STATIC EXCLUDE_FROM_ALL ${CORE_SOURCES})
  target_include_directories(tbnpb_core_f64 PUBLIC include)
  target_include_directories(tbnpb_core_f64 SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS})
  target_compile_options(tbnpb_core_f64 PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_core_f64 PUBLIC TBNPB_CORE_DOUBLE ${TBNPB_EIGEN_DEFS})
  target_link_libraries(tbnpb_core_f64 PUBLIC OpenMP::OpenMP_CXX)

  catkin_add_gtest(tbnpb_core_gradient_test test/gradient_test.cpp)
  target_link_libraries(tbnpb_core_gradient_test tbnpb_core_f64)
  target_compile_options(tbnpb_core_gradient_test PRIVATE ${TBNPB_CORE_FLAGS})

  catkin_add_gtest(tbnpb_core_test test/core_test.cpp test/model_io_test.cpp test/dataset_test.cpp
                   test/updater_test.cpp)
  target_link_libraries(tbnpb_core_test tbnpb_core)
  target_compile_options(tbnpb_core_test PRIVATE ${TBNPB_CORE_FLAGS})
  target_compile_definitions(tbnpb_core_test PRIVATE TBNPB_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")

  catkin_add_gtest(tbnpb_core_training_test test/training_test.cpp)
  target_link_libraries(tbnpb_core_training_test tbnpb_core)
  target_compile_options(tbnpb_core_training_test PRIVATE ${TBNPB_CORE_FLAGS})
endif()
