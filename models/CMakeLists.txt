# screener_models: synthetic cohort, (later) encoders, simulators, classifiers,
# agent; and the offline tool screener-lab.
file(GLOB SCREENER_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(screener_models STATIC ${SCREENER_MODELS_SOURCES})
target_include_directories(screener_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(screener_models PUBLIC screener_common PRIVATE spdlog::spdlog)

add_executable(screener-lab tools/screener_lab_main.cpp)
target_link_libraries(screener-lab PRIVATE screener_models screener_common CLI11::CLI11 spdlog::spdlog)
