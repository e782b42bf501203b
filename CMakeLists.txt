cmake_minimum_required(VERSION 3.22)
project(glassfuse VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(GLASSFUSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLASSFUSE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GLASSFUSE_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(GLASSFUSE_FUZZ "Build the libFuzzer targets (clang only; see scripts/fuzz)" OFF)
option(GLASSFUSE_UNITY_BUILD "Compile each target's sources in batches of 8 (a CMake unity build): every file
  parses OpenCV, Eigen and Fast DDS once per batch instead of once per file" ON)
if(GLASSFUSE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

if(GLASSFUSE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GLASSFUSE_SANITIZE OR GLASSFUSE_FUZZ)
  # GCC defines __SANITIZE_ADDRESS__ under ASan, clang 14 does not: tests that relax a timing or
  # memory bound under ASan read this instead.
  add_compile_definitions(GLASSFUSE_ASAN=1)
endif()
if(GLASSFUSE_FUZZ)
  # ASan + UBSan everywhere, to turn silent corruption into a crash; coverage feedback only where
  # glassfuse_fuzz_coverage() asks for it (below).
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer's coverage (8-bit counters and a hook on every comparison) on the code that parses
# outside bytes: the fuzzers' feedback. Not on the pipeline, map and simulator loops: the same tree
# runs the test suite in CI, and there the hooks made the simulator-driven tests time out (MapStage
# past 120 s).
function(glassfuse_fuzz_coverage target)
  if(GLASSFUSE_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# The Foxglove bridge (src/foxglove): JSON, and websocketpp on standalone asio (header-only).
find_package(nlohmann_json 3 REQUIRED)
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp REQUIRED)
find_path(ASIO_INCLUDE_DIR asio.hpp REQUIRED)

# Warnings are errors for the project's own code; generated code gets none of these flags.
set(GLASSFUSE_WARNINGS -Wall -Wextra -Wpedantic -Werror)
if(GLASSFUSE_FUZZ)
  set(GLASSFUSE_WARNINGS -Wall)  # clang's warning set differs from GCC's; the GCC build keeps -Werror
endif()
if(GLASSFUSE_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 with ASan at -O2 reports std::variant/std::optional<std::string> moves as "maybe
  # uninitialized" (false positives inside libstdc++); the plain build keeps the warning.
  list(APPEND GLASSFUSE_WARNINGS -Wno-maybe-uninitialized)
endif()
function(glassfuse_strict target)
  target_compile_options(${target} PRIVATE ${GLASSFUSE_WARNINGS})
endfunction()

# Where the shipped config (qos.xml, presets, scenarios) lives, so tools run from the build tree.
set(GLASSFUSE_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")

add_subdirectory(idl)
add_subdirectory(src)
add_subdirectory(components)
if(GLASSFUSE_FUZZ)
  add_subdirectory(test/fuzz)
endif()

if(GLASSFUSE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  # Test-only: a ROS 2 driver + viewer on Cyclone DDS for the interop test test_ros2_cyclone.
  find_package(CycloneDDS QUIET)
  if(CycloneDDS_FOUND)
    add_subdirectory(tools/cyclone-ros2-check)
    add_subdirectory(tools/cyclone-secure-check)
  else()
    message(WARNING "Cyclone DDS not found (Debian 12: cyclonedds-dev cyclonedds-tools; scripts/install-deps "
                    "installs them): tools/cyclone-ros2-check and the ROS 2 interop test test_ros2_cyclone are NOT built")
  endif()
  add_subdirectory(test)
endif()
