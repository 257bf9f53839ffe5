# screener_client: the command-line client of the screening server (HTTP(S)
# over Boost.Beast, the REST API v1 as typed calls, the simulate / interview /
# sessions commands, offline replay of a session store); `screener` is its
# thin main (cli/screener_main.cpp). See client/*.h and docs/client.md.
screener_library(screener_client
  DEPS screener_api screener_store screener_runtime screener_common nlohmann_json::nlohmann_json
  PRIVATE_DEPS screener_build_info Boost::system OpenSSL::SSL OpenSSL::Crypto CLI11::CLI11 Threads::Threads)

add_executable(screener cli/screener_main.cpp)
target_link_libraries(screener PRIVATE screener_client)
