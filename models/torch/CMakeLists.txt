# The libtorch plugin: every source that includes libtorch, as the shared
# module libscreener-torch.so in <build>/lib/screener (installed to
# <prefix>/lib/screener), which the programs open on first use
# (common/torch_plugin.h). screener_torch_impl is the same code as a static
# library, for the unit tests of its classes.
#
# The module carries its own copy of the plain-C++ libraries it uses (and the
# build information it names itself by), so they
# are compiled as position-independent code (-fno-semantic-interposition keeps
# their calls as direct as in an executable).
set(_plain screener_common screener_text screener_learn screener_agent screener_build_info)
set_target_properties(${_plain} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(_t ${_plain})
  target_compile_options(${_t} PRIVATE -fno-semantic-interposition)
endforeach()

add_library(screener_torch_impl STATIC
  aten_threads.cpp classifier_mlp.cpp dqn_torch.cpp torchscript_encoder.cpp
  user_simulator_trainer.cpp)
set_target_properties(screener_torch_impl PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(screener_torch_impl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(screener_torch_impl
  PUBLIC screener_learn screener_agent screener_text screener_common ${TORCH_LIBRARIES}
  PRIVATE Eigen3::Eigen Threads::Threads)

add_library(screener_torch MODULE plugin.cpp)
target_link_libraries(screener_torch PRIVATE screener_torch_impl screener_build_info)
# Only plugin.cpp's entry points are exported: the copies of the static
# libraries inside stay the module's own (bound locally, never interposed).
target_link_options(screener_torch PRIVATE -Wl,--exclude-libs,ALL)
# Every symbol resolved when the module is linked, not when it is opened
# (not under the sanitizers, whose runtime the program brings).
if(NOT SCREENER_SANITIZE)
  target_link_options(screener_torch PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(screener_torch PROPERTIES
  OUTPUT_NAME screener-torch
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/screener)
