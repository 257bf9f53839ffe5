# The screening server: server/store (the SQLite store) and the server proper
# (transport, API, command line); screener-server is its thin main.
add_subdirectory(store)

screener_library(screener_server
  DEPS screener_store screener_runtime screener_torchscript screener_common
  PRIVATE_DEPS Boost::system OpenSSL::SSL OpenSSL::Crypto CLI11::CLI11 spdlog::spdlog
               nlohmann_json::nlohmann_json Threads::Threads)

add_executable(screener-server tools/screener_server_main.cpp)
target_link_libraries(screener-server PRIVATE screener_server)
