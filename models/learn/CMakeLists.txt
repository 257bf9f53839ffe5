# screener_learn: classifiers, Platt scaling, splits, torch helpers (libtorch
# for the MLP classifier), the OpenBLAS network and Adam (blas_mlp.h).
screener_library(screener_learn
  DEPS screener_text screener_common
  PRIVATE_DEPS spdlog::spdlog Eigen3::Eigen ${TORCH_LIBRARIES} ${LIBLINEAR_LIBRARY} Threads::Threads)
target_include_directories(screener_learn PRIVATE ${OPENBLAS_INCLUDE_DIR})
target_link_libraries(screener_learn PUBLIC ${OPENBLAS_LIBRARY})
# sqrt vectorises only without errno (Adam's argument is never negative).
set_source_files_properties(adam_step.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
