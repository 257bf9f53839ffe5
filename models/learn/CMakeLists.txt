# screener_learn: classifiers, Platt scaling, splits, the OpenBLAS network and
# Adam (blas_mlp.h). Plain C++: "mlp" and the libtorch thread count go through
# the libtorch plugin (models/torch); versions.cpp reads only libtorch's
# version header.
screener_library(screener_learn
  DEPS screener_text screener_common
  PRIVATE_DEPS spdlog::spdlog Eigen3::Eigen ${LIBLINEAR_LIBRARY} Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(screener_learn PRIVATE ${OPENBLAS_INCLUDE_DIR})
find_path(TORCH_VERSION_INCLUDE_DIR torch/version.h PATHS ${TORCH_INCLUDE_DIRS} NO_DEFAULT_PATH
          REQUIRED)
set_source_files_properties(versions.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${TORCH_VERSION_INCLUDE_DIR}")
target_link_libraries(screener_learn PUBLIC ${OPENBLAS_LIBRARY})
# sqrt vectorises only without errno (Adam's argument is never negative).
set_source_files_properties(adam_step.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
