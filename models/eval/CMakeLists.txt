# screener_eval: baselines, the agent's evaluation, reports.
screener_library(screener_eval
  DEPS screener_trainer screener_runtime screener_learn screener_text screener_common
  PRIVATE_DEPS spdlog::spdlog Threads::Threads)
