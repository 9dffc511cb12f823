# A robot's loop around eisp (SPEC §8), built against the installed package:
#   cmake --install build --prefix P
#   cmake -S examples/robot_loop -B build-robot -DCMAKE_PREFIX_PATH=P && cmake --build build-robot
cmake_minimum_required(VERSION 3.20)
project(robot_loop LANGUAGES CXX)

find_package(eisp 0.4 CONFIG REQUIRED)

add_executable(robot_loop main.cpp)
target_compile_features(robot_loop PRIVATE cxx_std_20)
target_compile_options(robot_loop PRIVATE -Wall -Wextra -Werror)
target_link_libraries(robot_loop PRIVATE eisp::eisp)
