# One unit-test executable per library; tests mirror sources
# (tests/unit/<folder>/<source>_test.cpp tests <folder>/<source>.cpp). Each
# executable runs as one ctest process, or as SHARDS processes (GoogleTest's
# GTEST_TOTAL_SHARDS / GTEST_SHARD_INDEX) where it is long: libtorch's start-up
# costs about 0.6 s a process, so one process per test would cost minutes.
# SCREENER_UNIT_FILTER (regex on file names) builds a subset, for development.
set(SCREENER_UNIT_FILTER "" CACHE STRING "Only unit test files whose name matches this regex")

# Test code is compiled at SCREENER_TEST_OPT (default -O1, after the build
# type's -O3): the code under test keeps its libraries' optimisation, and the
# test files (over 40% of a cold build's compile time) cost about a third less.
set(SCREENER_TEST_OPT "-O1" CACHE STRING "Optimisation flag for the unit-test executables' own files")

# The source tree's absolute path is compiled into test_paths.cpp alone, so
# that a clone elsewhere misses ccache for one file, not for every test.
add_library(screener_test_paths STATIC ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_paths.cpp)
target_include_directories(screener_test_paths PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(screener_test_paths PRIVATE SCREENER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# screener_unit_tests(FOLDER LIBRARY [PLUGIN] [SHARDS n] [LINK extra libraries...])
# PLUGIN: the code under test may open the libtorch plugin (common/torch_plugin.h),
# so it is built with the tests (the sanitizer builds leave it out).
function(screener_unit_tests folder library)
  cmake_parse_arguments(ARG "PLUGIN" "SHARDS" "LINK" ${ARGN})
  if(NOT ARG_SHARDS)
    set(ARG_SHARDS 1)
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/*_test.cpp)
  if(SCREENER_UNIT_FILTER)
    list(FILTER _srcs INCLUDE REGEX "${SCREENER_UNIT_FILTER}")
  endif()
  if(NOT _srcs)
    return()
  endif()
  string(REPLACE "/" "_" _name ${folder})
  add_executable(unit_${_name} ${_srcs})
  # Tests build structs by aggregate initialisation, leaving defaulted fields
  # out; gcc 12 at -O1 also reports a Result<T> moved out of as a delete of
  # a non-heap object (a known false positive).
  target_compile_options(unit_${_name} PRIVATE ${SCREENER_TEST_OPT} -Wno-missing-field-initializers
                                               -Wno-free-nonheap-object)
  target_link_libraries(unit_${_name} PRIVATE ${library} ${ARG_LINK} screener_test_paths
                                               GTest::gtest GTest::gtest_main GTest::gmock)
  if(ARG_PLUGIN)
    add_dependencies(unit_${_name} screener_torch)
  endif()
  math(EXPR _last "${ARG_SHARDS} - 1")
  foreach(_i RANGE ${_last})
    set(_test unit.${_name})
    if(ARG_SHARDS GREATER 1)
      set(_test unit.${_name}.${_i})
    endif()
    add_test(NAME ${_test} COMMAND unit_${_name} --gtest_brief=1)
    set_tests_properties(${_test} PROPERTIES LABELS unit TIMEOUT 600
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${ARG_SHARDS};GTEST_SHARD_INDEX=${_i}")
  endforeach()
endfunction()

screener_unit_tests(common screener_common)
screener_unit_tests(common/api screener_api)
screener_unit_tests(models/text screener_text)
# The libtorch plugin's classes, linked as a static library.
screener_unit_tests(models/torch screener_torch_impl PLUGIN)
# blas_mlp_test holds the plain network to libtorch autograd.
find_package(Torch REQUIRED)
screener_unit_tests(models/learn screener_learn PLUGIN LINK screener_cohort ${TORCH_LIBRARIES})
screener_unit_tests(models/cohort screener_cohort)
# Tests above the learning layers train small fixtures (tests/unit/tiny_bundle.h)
# with the trainer and the synthetic generator; the libraries under test do not
# link those.
set(_fixture_libs screener_trainer screener_cohort)
screener_unit_tests(models/agent screener_agent PLUGIN LINK ${_fixture_libs})
screener_unit_tests(models/trainer screener_trainer PLUGIN SHARDS 2 LINK ${_fixture_libs})
screener_unit_tests(models/runtime screener_runtime PLUGIN LINK ${_fixture_libs})
screener_unit_tests(models/eval screener_eval PLUGIN SHARDS 2 LINK ${_fixture_libs})
screener_unit_tests(models/tools screener_lab PLUGIN LINK ${_fixture_libs})
screener_unit_tests(server/store screener_store)
screener_unit_tests(server/service screener_service PLUGIN LINK ${_fixture_libs})
screener_unit_tests(server screener_server PLUGIN LINK ${_fixture_libs})
screener_unit_tests(client screener_client PLUGIN LINK ${_fixture_libs})

# Static checks (scripts/test's lint stage): the layer rule.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME lint.layers
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lint/layers_test.py
                 ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(lint.layers PROPERTIES LABELS lint TIMEOUT 120)

# Integration tests: drive the real executables (build/bin) on real files.
file(GLOB _itests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.sh)
foreach(t ${_itests})
  get_filename_component(_name ${t} NAME_WE)
  add_test(NAME integration.${_name}
           COMMAND bash ${t} ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR})
  set_tests_properties(integration.${_name} PROPERTIES LABELS integration TIMEOUT 300)
endforeach()

if(SCREENER_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# Slow suites (label slow): not part of scripts/test; scripts/slow-tests runs
# them (docs/reliability.md records their last run).
add_test(NAME slow.crash_loop
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/crash_loop.py
                 ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} 50)
set_tests_properties(slow.crash_loop PROPERTIES LABELS slow TIMEOUT 1800)
add_test(NAME slow.soak
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/integration/soak.py
                 ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR} 1800 1000)
set_tests_properties(slow.soak PROPERTIES LABELS slow TIMEOUT 2700)
