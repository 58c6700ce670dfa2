cmake_minimum_required(VERSION 3.25)
project(ius_robot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Deployable builds: -O2, never -march=native.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

# Development aid while parts land in parallel: build only these src modules / test folders.
set(IUS_ONLY "" CACHE STRING "If set, only these src/ modules (e.g. board;control/model)")
set(IUS_ONLY_TESTS "" CACHE STRING "If set, only these tests/ and tools/bench/ folders")
option(IUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Werror)
if(IUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++ (std::regex, std::function)
  # when instrumented; the Release build keeps the warning as an error.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(IUS_SANITIZE=1)
endif()
# ThreadSanitizer build (make test-tsan): the threaded tests only (IPC, runtime, command socket,
# mesh ingest). TSan does not model std::atomic_thread_fence (GCC warns with -Wtsan); the seqlock's
# fences order relaxed atomics only, so nothing TSan checks depends on them.
option(IUS_TSAN "Build with ThreadSanitizer" OFF)
if(IUS_TSAN)
  if(IUS_SANITIZE)
    message(FATAL_ERROR "IUS_TSAN and IUS_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=thread)
  add_compile_definitions(IUS_TSAN=1)
endif()
# libFuzzer targets (make fuzz): a separate clang build, never part of the default one.
option(IUS_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(IUS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IUS_FUZZ needs clang (CXX=clang++-14): libFuzzer is part of clang")
  endif()
  # Every library gets the coverage instrumentation; only the fuzz mains link libFuzzer's main.
  # -Werror is tuned for GCC (the shipped compiler): clang-only warnings stay warnings here.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -Wno-error)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(IUS_FUZZ=1)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(IusTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
find_package(Catch2 2 REQUIRED)

# Where the boards live at build time (tests and benches read them from the source tree).
set(IUS_BOARDS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/boards)

enable_testing()
include(Catch)

add_subdirectory(src)
add_subdirectory(tests)
add_subdirectory(tools)
if(IUS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
include(Packaging)
