# libFuzzer targets for every reader (docs/testing.md "Fuzzing"). A project of its own, configured with clang:
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build-fuzz
# It compiles only the readers and what they need, with ASan, UBSan and the fuzzer's coverage instrumentation,
# so it builds in about a minute on 2 cores; tools/dev.sh test runs each target for ARAMIS_FUZZ_SECONDS.
cmake_minimum_required(VERSION 3.22)
project(aramis_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
get_filename_component(ARAMIS_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(GSL REQUIRED)

set(sanitize -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(aramis_fuzz_readers STATIC
  ${ARAMIS_ROOT}/src/model/json_reader.cpp
  ${ARAMIS_ROOT}/src/io/csv.cpp
  ${ARAMIS_ROOT}/src/io/trajectory_csv.cpp
  ${ARAMIS_ROOT}/src/io/master_script.cpp
  ${ARAMIS_ROOT}/src/io/utf8.cpp
  ${ARAMIS_ROOT}/src/io/text.cpp
  ${ARAMIS_ROOT}/src/study/measures.cpp
  ${ARAMIS_ROOT}/src/study/statistics.cpp
  ${ARAMIS_ROOT}/src/study/study_design.cpp
  ${ARAMIS_ROOT}/src/skill/jigsaws.cpp
  ${ARAMIS_ROOT}/src/skill/task.cpp
  ${ARAMIS_ROOT}/src/skill/task_expand.cpp
  ${ARAMIS_ROOT}/src/trajectory/keyframe_plan.cpp
  ${ARAMIS_ROOT}/src/storage/store_url.cpp
  ${ARAMIS_ROOT}/src/hal/melfa/r3_protocol.cpp
  ${ARAMIS_ROOT}/src/hal/melfa/mxt_packet.cpp
  ${ARAMIS_ROOT}/src/hal/force_datagram.cpp
  ${ARAMIS_ROOT}/src/hal/kuka/kuka_protocol.cpp
  ${ARAMIS_ROOT}/src/hal/force_amplifier.cpp)
# Scenes, set-ups, robots and instruments: the model layer and the kinematics it builds.
file(GLOB model_sources ${ARAMIS_ROOT}/src/model/*.cpp ${ARAMIS_ROOT}/src/kinematics/*.cpp)
list(REMOVE_ITEM model_sources ${ARAMIS_ROOT}/src/model/json_reader.cpp)
target_sources(aramis_fuzz_readers PRIVATE ${model_sources})
target_include_directories(aramis_fuzz_readers PUBLIC ${ARAMIS_ROOT}/include)
target_compile_definitions(aramis_fuzz_readers PRIVATE ARAMIS_SOURCE_DATA_DIR="${ARAMIS_ROOT}")
target_link_libraries(aramis_fuzz_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json GSL::gsl)
target_compile_options(aramis_fuzz_readers PUBLIC -O1 -g1 ${sanitize})

foreach(name json csv protocols)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE aramis_fuzz_readers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
