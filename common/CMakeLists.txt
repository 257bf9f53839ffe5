# screener_common: status, catalogue, corpus formats, CHAT reader, question
# mapping, import pipeline, stats, progress, the libtorch plugin's loader.
# Depends on nothing of ours.
screener_library(screener_common
  DEPS nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE_DEPS OpenSSL::Crypto spdlog::spdlog ${CMAKE_DL_LIBS})
# Only the file that needs the schema path gets it (the other objects stay the
# same across checkouts, which keeps compiler caches warm).
set_source_files_properties(catalogue.cpp PROPERTIES
  COMPILE_DEFINITIONS SCREENER_SCHEMA_DIR_DEFAULT="${SCREENER_SCHEMA_DIR}")

add_subdirectory(api)

# screener_build_info: GetBuildInfo() (common/build_info.h), generated at
# build time by cmake/build_info.cmake (version, git commit, build type).
# Its own library, linked only by the binaries' libraries (client, lab,
# server): the commit changes with every commit, and nothing else should
# rebuild for it. -DSCREENER_GIT_COMMIT=... names the commit where the
# sources are not a git checkout (a container build).
set(SCREENER_GIT_COMMIT "" CACHE STRING "git commit for --version (default: git rev-parse)")
set(_build_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(screener_build_info_gen
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_build_info_cpp}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -DCOMMIT=${SCREENER_GIT_COMMIT} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${_build_info_cpp}
  COMMENT "build information (version, commit, build type)" VERBATIM)
add_library(screener_build_info STATIC ${_build_info_cpp})
add_dependencies(screener_build_info screener_build_info_gen)
target_include_directories(screener_build_info PUBLIC ${PROJECT_SOURCE_DIR})
