cmake_minimum_required(VERSION 3.22)
project(aramis VERSION 0.1.0 LANGUAGES CXX)

# ARAMIS: control, planning and skill-transfer system of a four-arm surgical robot.
# Layering (docs/architecture.md): one static library per headless layer (aramis::kinematics ... aramis::control,
# together aramis::core); aramis::view adds Coin3D; the GUI adds Qt widgets and SoQt. The build enforces the graph
# (cmake/AramisLayers.cmake).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(ARAMIS_BUILD_GUI "Build the Coin3D views and the Qt application" ON)
option(ARAMIS_BUILD_BENCHMARKS "Build Google Benchmark binaries" ON)
option(ARAMIS_BUILD_TESTS "Build the GoogleTest suite" ON)
set(ARAMIS_SANITIZE "" CACHE STRING "Sanitizer set: '', 'address' (ASan+UBSan) or 'thread'")
option(ARAMIS_UNITY_BUILD "Compile each target's sources in batches of 8 (one compiler run parses the shared \
Eigen/gtest headers once per batch); tools/dev.sh uses it for the sanitizer builds" OFF)
if(ARAMIS_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # A batch includes its sources, so g++ judges their anonymous-namespace types as if they sat in a header.
  add_compile_options(-Wno-subobject-linkage)
endif()

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)
include(cmake/Linker.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

# Where the shipped data (models/, shaders/) lives: the source tree for a build
# tree, overridable at run time with ARAMIS_DATA_DIR.
set(ARAMIS_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
aramis_write_layer_graph(${PROJECT_BINARY_DIR}/aramis-layers.txt)
add_subdirectory(tools)
if(ARAMIS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/AramisInstall.cmake)
