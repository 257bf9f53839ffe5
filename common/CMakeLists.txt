# screener_common: catalogue, corpus formats, CHAT reader, question mapping,
# import pipeline. Depends on nothing of ours.
find_package(OpenSSL REQUIRED)

file(GLOB SCREENER_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(screener_common STATIC ${SCREENER_COMMON_SOURCES})
target_include_directories(screener_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(screener_common
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE OpenSSL::Crypto spdlog::spdlog)
target_compile_definitions(screener_common PRIVATE
  SCREENER_SCHEMA_DIR_DEFAULT="${SCREENER_SCHEMA_DIR}")
