cmake_minimum_required(VERSION 3.25)
project(screener VERSION 0.1.0 LANGUAGES CXX)

# Options ---------------------------------------------------------------------
option(SCREENER_BUILD_TESTS "Build unit and integration tests" ON)
# The benchmarks (tests/bench) are built by the scripts that run them
# (scripts/bench, bench-dqn, bench-server, slow-tests pass ON), not by the
# default build that scripts/test and scripts/serve make.
option(SCREENER_BUILD_BENCHMARKS "Build Google Benchmark targets in tests/bench" OFF)
# The fuzz build (scripts/fuzz, docs/reliability.md): clang only, every object
# with AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage;
# builds only the libraries without libtorch and the harnesses in tests/fuzz.
option(SCREENER_FUZZ "Build only the libFuzzer harnesses (tests/fuzz); needs clang" OFF)
# Unity builds of the targets listed in cmake/unity.cmake (faster cold builds).
option(SCREENER_UNITY "Compile the targets of cmake/unity.cmake in batches (unity build)" ON)
# The sanitizer builds of the tests (scripts/test --sanitize LIST; clang):
# "address,undefined" or "thread". Any report aborts the test.
set(SCREENER_SANITIZE "" CACHE STRING "clang sanitizers for every object: address,undefined or thread")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)
if(SCREENER_SANITIZE)
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=${SCREENER_SANITIZE}
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SCREENER_SANITIZE})
endif()
if(SCREENER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SCREENER_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  set(SCREENER_BUILD_TESTS OFF)
  set(SCREENER_BUILD_BENCHMARKS OFF)
  # Any UB report aborts, so libFuzzer keeps the input as a crash.
  add_compile_options(-g -fno-omit-frame-pointer -fsanitize=address,undefined
                      -fno-sanitize-recover=all -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()

# Where the product's data files live (catalogue, migrations, schemas).
set(SCREENER_SCHEMA_DIR ${CMAKE_SOURCE_DIR}/schema)

# Dependencies: Debian 12 packages only (see docs/dependencies.md) ------------
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# One library per folder; docs/architecture.md gives the layers and the rule
# for each. Every target includes from the source root ("models/agent/dqn.h"),
# so an include line names the layer it reaches into; tests/layers_test.py
# refuses an include from a lower layer into a higher one.
#
# screener_library(NAME [TORCH] DEPS ...): the *.cpp of the current folder
# (not its subfolders, not *_main.cpp) as the static library NAME.
function(screener_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  list(FILTER _srcs EXCLUDE REGEX "_main\\.cpp$")
  add_library(${name} STATIC ${_srcs})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_definitions(${name} PRIVATE SCREENER_VERSION="${PROJECT_VERSION}")
endfunction()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(OpenSSL REQUIRED)
find_package(SQLite3 REQUIRED)
# OpenBLAS (libopenblas-dev) for the plain-C++ training path (models/learn/blas_mlp.h):
# its own cblas.h, not the reference one libblas-dev may also install.
find_path(OPENBLAS_INCLUDE_DIR openblas_config.h
          PATHS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-pthread
                /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-openmp
                /usr/include/openblas REQUIRED)
find_library(OPENBLAS_LIBRARY openblas REQUIRED)

add_subdirectory(common)
add_subdirectory(models)
add_subdirectory(server)
if(SCREENER_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  include(cmake/unity.cmake)
  return()
endif()
add_subdirectory(client)
include(cmake/install.cmake)
include(cmake/package.cmake)

if(SCREENER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
include(cmake/unity.cmake)
