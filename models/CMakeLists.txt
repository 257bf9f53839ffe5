# The models layers (docs/architecture.md). libtorch is linked only by the
# libtorch plugin (models/torch, libscreener-torch.so), which the programs
# open when they first need it (common/torch_plugin.h); every other layer is
# plain C++.
if(SCREENER_FUZZ)
  # The fuzz build links no libtorch: only the plain C++ layers the server uses.
  find_library(FASTTEXT_LIBRARY NAMES fasttext REQUIRED)
  add_subdirectory(text)
  add_subdirectory(agent)
  add_subdirectory(runtime)
  return()
endif()
find_package(Torch REQUIRED)
find_library(LIBLINEAR_LIBRARY NAMES linear REQUIRED)
find_library(FASTTEXT_LIBRARY NAMES fasttext REQUIRED)

add_subdirectory(text)
add_subdirectory(learn)
add_subdirectory(cohort)
add_subdirectory(agent)
add_subdirectory(trainer)
add_subdirectory(torch)
add_subdirectory(runtime)
add_subdirectory(eval)
add_subdirectory(tools)
