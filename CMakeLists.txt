cmake_minimum_required(VERSION 3.20)
project(eisp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EISP_BUILD_TESTS "Build the test suite" ON)
option(EISP_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(EISP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EISP_FUZZ "Build the libFuzzer target (needs clang)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings are errors on our own targets only.
set(EISP_WARNINGS -Wall -Wextra -Werror)
if(EISP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(apps)

if(EISP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EISP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
