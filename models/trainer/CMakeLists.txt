# screener_trainer: training of simulators, scorer and agent, and the bundle
# writer. Plain C++; the per-participant simulators and the torch DQN backend
# are trained in the libtorch plugin (models/torch).
screener_library(screener_trainer
  DEPS screener_runtime screener_agent screener_learn screener_text screener_common
  PRIVATE_DEPS Eigen3::Eigen Threads::Threads)
