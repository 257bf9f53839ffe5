# The screening server: server/store (the SQLite store), server/service (the
# screening core: sessions, auth, rate limits, typed calls) and the edge here
# (transport, route table and JSON, metrics, command line); screener-server is its thin main.
add_subdirectory(store)
add_subdirectory(service)

screener_library(screener_server
  DEPS screener_service screener_api screener_store screener_runtime screener_torchscript screener_common
  PRIVATE_DEPS screener_build_info Boost::system OpenSSL::SSL OpenSSL::Crypto CLI11::CLI11 spdlog::spdlog
               nlohmann_json::nlohmann_json Threads::Threads)

add_executable(screener-server tools/screener_server_main.cpp)
target_link_libraries(screener-server PRIVATE screener_server)
# Where scripts/build puts the built page (client/web): served by default.
target_compile_definitions(screener_server PRIVATE SCREENER_WEB_DIR_DEFAULT="${CMAKE_BINARY_DIR}/web")
