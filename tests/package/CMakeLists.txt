# A lab's own tool built against an installed ARAMIS (docs/install.md): tests/checks/check_package.sh installs the
# build into a temporary prefix, configures this project with CMAKE_PREFIX_PATH=PREFIX and runs the tool.
cmake_minimum_required(VERSION 3.22)
project(aramis_package_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(aramis 0.1 REQUIRED)

# One layer: its headers and those of what it uses, nothing else.
add_executable(robot_roundtrip robot_roundtrip.cpp)
target_link_libraries(robot_roundtrip PRIVATE aramis::model)
# The whole core, with the libraries the layers link privately (SQLite, MariaDB, GSL, librsvg).
add_executable(store_roundtrip store_roundtrip.cpp)
target_link_libraries(store_roundtrip PRIVATE aramis::core)
target_compile_definitions(store_roundtrip PRIVATE ARAMIS_PACKAGE_DATA_DIR="${ARAMIS_DATA_DIR}")
