include(GoogleTest)

# One unit-test executable per library; tests mirror sources
# (tests/unit/<library>/<source>_test.cpp).
# SCREENER_UNIT_FILTER (regex on file names) builds a subset, for development.
set(SCREENER_UNIT_FILTER "" CACHE STRING "Only unit test files whose name matches this regex")
foreach(lib common models store client)
  # unit_<lib> tests screener_<lib>; the tests live in the folder of the library's sources.
  set(_dir ${lib})
  set(_target screener_${lib})
  if(lib STREQUAL "store")
    # tests/unit/server covers the store and the server core (API, transport).
    set(_dir server)
    set(_target screener_server_core)
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${_dir}/*_test.cpp)
  if(SCREENER_UNIT_FILTER)
    list(FILTER _srcs INCLUDE REGEX "${SCREENER_UNIT_FILTER}")
  endif()
  if(_srcs)
    add_executable(unit_${lib} ${_srcs})
    target_link_libraries(unit_${lib} PRIVATE ${_target} GTest::gtest GTest::gtest_main
                                              GTest::gmock)
    target_compile_definitions(unit_${lib} PRIVATE
      SCREENER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(unit_${lib} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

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
