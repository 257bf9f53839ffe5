# screener_learn: classifiers, Platt scaling, splits, torch helpers (libtorch
# for the MLP classifier).
screener_library(screener_learn
  DEPS screener_text screener_common
  PRIVATE_DEPS spdlog::spdlog Eigen3::Eigen ${TORCH_LIBRARIES} ${LIBLINEAR_LIBRARY} Threads::Threads)
