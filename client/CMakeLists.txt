# screener_client: the command-line client of the screening server (HTTP(S)
# client over Boost.Beast, the REST API v1 as typed calls, the simulate /
# interview / sessions commands, offline replay of a session store); the
# `screener` executable is its thin main (cli/screener_main.cpp).
# See client/include/screener/client/*.h and docs/client.md.
find_package(Boost 1.74 REQUIRED COMPONENTS system)
find_package(OpenSSL REQUIRED)

file(GLOB SCREENER_CLIENT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(screener_client STATIC ${SCREENER_CLIENT_SOURCES})
target_include_directories(screener_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(screener_client PRIVATE SCREENER_VERSION="${PROJECT_VERSION}")
target_link_libraries(screener_client
  PUBLIC screener_store screener_models screener_common nlohmann_json::nlohmann_json
  PRIVATE Boost::system OpenSSL::SSL OpenSSL::Crypto CLI11::CLI11 Threads::Threads)

add_executable(screener cli/screener_main.cpp)
target_link_libraries(screener PRIVATE screener_client)
