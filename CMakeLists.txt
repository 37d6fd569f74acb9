cmake_minimum_required(VERSION 3.18)
project(dmoc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(GTest REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# KLU: SUNDIALS' sunlinsolklu target brings SuiteSparse's klu with it.

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Sanitizer builds (scripts/test-sanitizers): DMOC_SANITIZE=address,undefined or thread. Every
# report is an error (no recovery), so a finding fails its test.
set(DMOC_SANITIZE "" CACHE STRING "Sanitizers to build with (address,undefined | thread), empty for none")
if(DMOC_SANITIZE)
  add_compile_options(-fsanitize=${DMOC_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${DMOC_SANITIZE})
endif()
option(DMOC_BUILD_BENCH "Build bench/ (benchmarks and the IPOPT baseline)" ON)
option(DMOC_PYTHON "Build the Python module dmoc (python/) when pybind11 and numpy are found" ON)

# Fuzzing (tests/fuzz, scripts/fuzz): every library built with AddressSanitizer,
# UndefinedBehaviorSanitizer (aborting on the first report) and libFuzzer's coverage
# instrumentation; the fuzz executables link libFuzzer. The tests of such a build run under
# the same sanitizers. Needs clang (Debian's clang and libclang-rt-dev).
option(DMOC_FUZZ "build the libFuzzer targets of tests/fuzz (clang only)" OFF)
if(DMOC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DMOC_FUZZ=ON needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang")
  endif()
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
include_directories(${PROJECT_SOURCE_DIR})

# Precompiled headers, for the sanitizer stage's two cold builds (scripts/test-sanitizers turns
# them on): each library parses the standard headers, Eigen and (apps) fmt, nlohmann/json and
# yaml-cpp once instead of once per file. Off by default: ccache caches a build that uses them
# only with its pch sloppiness settings, and incremental builds gain little.
option(DMOC_PRECOMPILED_HEADERS "precompile the common headers of each library" OFF)
function(dmoc_precompile_headers target)
  if(DMOC_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE <algorithm> <chrono> <cmath> <functional> <map>
                              <memory> <string> <vector> <Eigen/Dense> ${ARGN})
  endif()
endfunction()

# Targets shared by every folder.
set(DMOC_SUNDIALS_LIBS
    SUNDIALS::idas_shared SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixsparse_shared
    SUNDIALS::sunlinsolklu_shared SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)

enable_testing()
set(_dirs common optim dae ocp design testing problems apps)
if(DMOC_BUILD_BENCH)
  list(APPEND _dirs bench)
endif()
# The Python module: Debian's interpreter (/usr/bin/python3, whose dist-packages hold Debian's
# numpy and pytest; a pyenv shim earlier on PATH has neither), its headers, numpy, pybind11.
# Not in sanitizer or fuzz builds, whose libraries an unsanitized interpreter cannot load.
if(DMOC_PYTHON AND NOT DMOC_SANITIZE AND NOT DMOC_FUZZ)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    list(APPEND _dirs python)
  else()
    message(STATUS "dmoc: the Python module is not built (needs python3-dev, python3-numpy, "
                   "pybind11-dev: scripts/packages)")
  endif()
endif()
foreach(dir ${_dirs})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(tests)
