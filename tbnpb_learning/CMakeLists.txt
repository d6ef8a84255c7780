cmake_minimum_required(VERSION 3.10)
project(tbnpb_learning)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS tbnpb_msgs)
find_package(Eigen3 REQUIRED)

# The network's GEMMs are the hot path of training, the online update and control: build the
# core for this machine's vector units. EIGEN_MAX_ALIGN_BYTES=16 keeps Eigen's memory layout
# the same as in code built without these flags (PCL, the nodes), so objects can cross.
option(TBNPB_NATIVE "build the TBNPB core with -march=native" ON)
set(TBNPB_CORE_FLAGS -Wall -Wextra)
if(TBNPB_NATIVE)
  # GCC 12 flags its own AVX-512 intrinsics (_mm512_undefined_ps) as maybe-uninitialized once
  # Eigen's tanh is inlined: a false positive in a system header, not in our code.
  list(APPEND TBNPB_CORE_FLAGS -march=native -Wno-maybe-uninitialized)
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

install(TARGETS tbnpb_core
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
