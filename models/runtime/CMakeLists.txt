# screener_runtime: bundle loading and the screening session: what the server
# and the client link. Plain C++.
screener_library(screener_runtime
  DEPS screener_agent screener_text screener_common
  PRIVATE_DEPS spdlog::spdlog)
