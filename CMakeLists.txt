cmake_minimum_required(VERSION 3.25)
project(screener VERSION 0.1.0 LANGUAGES CXX)

# Options ---------------------------------------------------------------------
option(SCREENER_BUILD_TESTS "Build unit and integration tests" ON)
option(SCREENER_BUILD_BENCHMARKS "Build Google Benchmark targets in tests/bench" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)

# Where the product's data files live (catalogue, migrations, schemas).
set(SCREENER_SCHEMA_DIR ${CMAKE_SOURCE_DIR}/schema)

# Dependencies: Debian 12 packages only (see docs/dependencies.md) ------------
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(models)
add_subdirectory(server)
add_subdirectory(client)

if(SCREENER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
