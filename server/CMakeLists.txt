# The screening server: server/store (the SQLite store), server/service (the
# screening core: sessions, auth, rate limits, typed calls) and the edge here
# (transport, route table and JSON, metrics, command line); screener-server is its thin main.
add_subdirectory(store)
add_subdirectory(service)

if(SCREENER_FUZZ)
  # The fuzz build: the edge without the command line.
  add_library(screener_server STATIC api.cpp http_server.cpp metrics.cpp process_metrics.cpp
                                     web_root.cpp)
  target_include_directories(screener_server PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(screener_server
    PUBLIC screener_service screener_api screener_store screener_runtime screener_common
    PRIVATE screener_build_info Boost::system OpenSSL::SSL OpenSSL::Crypto spdlog::spdlog
            nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_definitions(screener_server PRIVATE SCREENER_VERSION="${PROJECT_VERSION}")
  return()
endif()

screener_library(screener_server
  DEPS screener_service screener_api screener_store screener_runtime screener_common
  PRIVATE_DEPS screener_build_info Boost::system OpenSSL::SSL OpenSSL::Crypto CLI11::CLI11 spdlog::spdlog
               nlohmann_json::nlohmann_json Threads::Threads)

add_executable(screener-server tools/screener_server_main.cpp)
target_link_libraries(screener-server PRIVATE screener_server)
# jemalloc as the server's malloc (docs/dependencies.md): about 11% less CPU per
# durable turn than glibc's (docs/benchmarks.md). Not under the sanitizers,
# which bring their own allocator.
if(NOT SCREENER_SANITIZE)
  find_library(JEMALLOC_LIBRARY NAMES jemalloc REQUIRED)
  target_link_libraries(screener-server PRIVATE ${JEMALLOC_LIBRARY})
endif()
# A bundle of the TorchScript encoder opens the libtorch plugin (common/torch_plugin.h).
add_dependencies(screener-server screener_torch)
# Where scripts/build puts the built page (client/web): served by default.
target_compile_definitions(screener_server PRIVATE SCREENER_WEB_DIR_DEFAULT="${CMAKE_BINARY_DIR}/web")
