# screener_lab: the offline tool's commands; screener-lab is its main.
screener_library(screener_lab
  DEPS screener_eval screener_runtime screener_trainer screener_cohort screener_learn
       screener_text screener_common
  PRIVATE_DEPS screener_build_info CLI11::CLI11 spdlog::spdlog)
add_executable(screener-lab screener_lab_main.cpp)
target_link_libraries(screener-lab PRIVATE screener_lab)
# Opened at run time (common/torch_plugin.h), so built with the program.
add_dependencies(screener-lab screener_torch)
