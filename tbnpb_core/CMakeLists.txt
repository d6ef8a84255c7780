cmake_minimum_required(VERSION 3.10)
project(tbnpb_core)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# tbnpb_msgs for its header-only grasp label (grasp_label.h, the STL alone); nothing of ROS is linked.
find_package(catkin REQUIRED COMPONENTS tbnpb_msgs)
find_package(Eigen3 REQUIRED)
# Eigen runs its large matrix products (training batches) on OpenMP threads.
find_package(OpenMP REQUIRED)

# The network's GEMMs are the hot path of training, the online update and control: build the
# core with AVX2 + FMA when this machine has them. x86-64-v3 measured faster here than
# -march=native with AVX-512 (Eigen's float GEMM: ~44 vs ~31 GMAC/s on a 300x300 product).
# Eigen objects cross between the core and code built without these flags (the nodes, other
# packages): EIGEN_MAX_ALIGN_BYTES=16 keeps fixed-size layouts the same, and
# EIGEN_MALLOC_ALREADY_ALIGNED=0 makes every translation unit allocate and free Eigen's heap
# memory the same way (with AVX, Eigen would otherwise mix its own aligned allocator with
# plain malloc/free across the boundary). Every user sees the same definitions
# (cmake/tbnpb_core-extras.cmake.in).
option(TBNPB_SIMD "build the TBNPB core for AVX2 + FMA when the CPU has them" ON)
# The same instruction set for the code around the core that tbnpb_learning builds (the learning
# node, the tools): exported as tbnpb_core_SIMD_FLAGS (cmake/tbnpb_core-extras.cmake.in).
set(TBNPB_CORE_SIMD_FLAGS "")
if(TBNPB_SIMD AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo _cpuinfo)
  if(_cpuinfo MATCHES " avx2 " AND _cpuinfo MATCHES " fma ")
    set(TBNPB_CORE_SIMD_FLAGS -march=x86-64-v3)
    message(STATUS "tbnpb_core: built with -march=x86-64-v3 (AVX2, FMA)")
  endif()
endif()
set(TBNPB_CORE_FLAGS -Wall -Wextra ${TBNPB_CORE_SIMD_FLAGS})
set(TBNPB_EIGEN_DEFS EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES tbnpb_core
  CATKIN_DEPENDS tbnpb_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS tbnpb_core-extras.cmake)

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
  message(STATUS "tbnpb_core: AVX-512 panel kernel compiled in (used when the CPU has AVX-512F)")
endif()

# libtbnpb_core: Eigen, OpenMP and the STL only, no ROS.
add_library(tbnpb_core ${CORE_SOURCES})
target_include_directories(tbnpb_core PUBLIC include)
target_include_directories(tbnpb_core SYSTEM PUBLIC ${EIGEN3_INCLUDE_DIRS} ${tbnpb_msgs_INCLUDE_DIRS})
target_compile_options(tbnpb_core PRIVATE ${TBNPB_CORE_FLAGS})
target_compile_definitions(tbnpb_core PUBLIC ${TBNPB_EIGEN_DEFS})
target_link_libraries(tbnpb_core PUBLIC OpenMP::OpenMP_CXX)

install(TARGETS tbnpb_core
        ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
        LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The analytic PR2 as the dataset's arm (header only, over tbnpb_kinematics' test oracle), for
  # these tests and the packages' benchmarks; not installed.
  find_package(tbnpb_kinematics REQUIRED)
  set(TBNPB_TEST_SUPPORT_INCLUDE ${PROJECT_SOURCE_DIR}/test/include ${tbnpb_kinematics_SOURCE_PREFIX}/test/include)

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

  # The learning node's ROS-free parts: tip/command pairing and the state file.
  catkin_add_gtest(tbnpb_core_pairing_test test/pairing_test.cpp)
  target_link_libraries(tbnpb_core_pairing_test tbnpb_core)
  target_compile_options(tbnpb_core_pairing_test PRIVATE ${TBNPB_CORE_FLAGS})

  catkin_add_gtest(tbnpb_core_training_test test/training_test.cpp)
  target_link_libraries(tbnpb_core_training_test tbnpb_core)
  target_compile_options(tbnpb_core_training_test PRIVATE ${TBNPB_CORE_FLAGS})

endif()
