# screener_agent: the MCI scorer, user simulators, the dialogue
# environment and the Q-policy: plain C++ inference (Eigen, no libtorch).
screener_library(screener_agent
  DEPS screener_text screener_common
  PRIVATE_DEPS Eigen3::Eigen)
