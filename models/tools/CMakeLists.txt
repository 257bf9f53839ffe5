# screener_lab: the offline tool's commands; screener-lab is its main.
screener_library(screener_lab
  DEPS screener_eval screener_runtime screener_trainer screener_cohort screener_torchscript
       screener_learn screener_text screener_common
  PRIVATE_DEPS screener_build_info CLI11::CLI11 spdlog::spdlog
  # Every command's file includes lab_flags.h, and through it CLI11.
  PCH ${SCREENER_PCH_COMMON} <CLI/CLI.hpp> ${PROJECT_SOURCE_DIR}/models/tools/lab_flags.h)
add_executable(screener-lab screener_lab_main.cpp)
target_link_libraries(screener-lab PRIVATE screener_lab)
