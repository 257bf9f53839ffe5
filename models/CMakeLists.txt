# screener_models: synthetic cohort, (later) encoders, simulators, classifiers,
# agent; and the offline tool screener-lab.
# libtorch (user simulators, MLP classifier, DQN, TorchScript encoders); its
# headers are included only by the sources that need them.
find_package(Torch REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_library(LIBLINEAR_LIBRARY NAMES linear REQUIRED)
find_library(FASTTEXT_LIBRARY NAMES fasttext REQUIRED)

file(GLOB SCREENER_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(screener_models STATIC ${SCREENER_MODELS_SOURCES})
target_include_directories(screener_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(screener_models PRIVATE SCREENER_VERSION="${PROJECT_VERSION}")
target_link_libraries(screener_models
  PUBLIC screener_common
  PRIVATE spdlog::spdlog Eigen3::Eigen ${TORCH_LIBRARIES} ${LIBLINEAR_LIBRARY} ${FASTTEXT_LIBRARY} Threads::Threads)

add_executable(screener-lab tools/screener_lab_main.cpp)
target_link_libraries(screener-lab PRIVATE screener_models screener_common CLI11::CLI11 spdlog::spdlog)
