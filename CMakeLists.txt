cmake_minimum_required(VERSION 3.25)
project(coverwalk VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks for something else: the planner is numerical code
# and the test suite runs whole pipelines.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COVERWALK_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(COVERWALK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COVERWALK_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(COVERWALK_BUILD_PYTHON "Build the Python module coverwalk (experiments/python)" ON)

# Where the shared meshes live (../shared next to the checkout, as on CI).
set(COVERWALK_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding meshes/ with the public test meshes")

# Sanitizer builds (CMakePresets.json: presets `sanitize` and `tsan`). The
# flags go on every target of the project, tests included, at compile and link
# time; the dependencies are Debian's uninstrumented builds.
set(COVERWALK_SANITIZE "" CACHE STRING
    "Sanitizers to build with: empty, 'address,undefined' or 'thread'")
set_property(CACHE COVERWALK_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")
if(COVERWALK_SANITIZE STREQUAL "address,undefined")
  # Any UB report is fatal (the test fails instead of printing and going on);
  # frame pointers give ASan's malloc/free stacks their depth.
  set(coverwalk_sanitize_flags
      -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(COVERWALK_SANITIZE STREQUAL "thread")
  set(coverwalk_sanitize_flags -fsanitize=thread -fno-omit-frame-pointer)
elseif(NOT COVERWALK_SANITIZE STREQUAL "")
  message(FATAL_ERROR "COVERWALK_SANITIZE='${COVERWALK_SANITIZE}': accepted are "
                      "'' (none), 'address,undefined' and 'thread'")
endif()
if(coverwalk_sanitize_flags)
  add_compile_options(${coverwalk_sanitize_flags})
  add_link_options(${coverwalk_sanitize_flags})
endif()

add_library(coverwalk_warnings INTERFACE)
target_compile_options(coverwalk_warnings INTERFACE -Wall -Wextra)
if(COVERWALK_WERROR)
  target_compile_options(coverwalk_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

# libFuzzer harnesses (tests/fuzz/, CMakePresets.json preset `fuzz`): every
# target of the project is compiled with coverage instrumentation for
# libFuzzer plus AddressSanitizer and UndefinedBehaviorSanitizer (any UB
# report aborts, so libFuzzer counts it as a crash); the harness executables
# add -fsanitize=fuzzer at link time (tests/fuzz/CMakeLists.txt). The
# dependencies are Debian's uninstrumented builds. Without this option the
# harness sources are still compiled, into replay tests (tests/fuzz/).
option(COVERWALK_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(COVERWALK_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "COVERWALK_FUZZ=ON needs clang (libFuzzer); "
                        "CMAKE_CXX_COMPILER is ${CMAKE_CXX_COMPILER_ID}: use the `fuzz` preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# `cmake --install build [--prefix P]` (default prefix /usr/local) installs
# P/bin/coverwalk and what it needs at run time, P/share/coverwalk/
# (experiments/CMakeLists.txt).
include(GNUInstallDirs)

# The Python module (experiments/python/) is a shared object that links the
# project's static libraries, so their code must be position-independent.
# The interpreter is Debian's /usr/bin/python3 when there is one (its
# python3-numpy and python3-pytest are what install_deps.sh installs), not
# whatever python3 comes first on PATH (pyenv, conda); -DPython3_EXECUTABLE=
# chooses another.
if(COVERWALK_BUILD_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

add_subdirectory(core)
add_subdirectory(solvers)
add_subdirectory(experiments)

if(COVERWALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
elseif(COVERWALK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
