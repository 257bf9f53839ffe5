# screener_trainer: training of simulators, scorer and agent, and the bundle
# writer (libtorch).
screener_library(screener_trainer
  DEPS screener_runtime screener_agent screener_learn screener_torchscript screener_text
       screener_common
  PRIVATE_DEPS Eigen3::Eigen ${TORCH_LIBRARIES} Threads::Threads)
