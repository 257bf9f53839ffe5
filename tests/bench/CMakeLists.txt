# Benchmarks (Google Benchmark). Not part of ctest; run with scripts/bench.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(b ${_benches})
  get_filename_component(_name ${b} NAME_WE)
  add_executable(${_name} ${b})
  target_link_libraries(${_name} PRIVATE screener_lab benchmark::benchmark)
  add_dependencies(${_name} screener_torch)
  target_compile_definitions(${_name} PRIVATE SCREENER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The TorchScript encoder's benchmark times the class itself.
target_link_libraries(torchscript_encoder_bench PRIVATE screener_torch_impl)

# The DQN step against PyTorch (scripts/bench runs both on the same file).
add_executable(dqn_compare dqn_compare.cpp)
target_link_libraries(dqn_compare PRIVATE screener_lab)
add_dependencies(dqn_compare screener_torch)

# A load client for screener-server (scripts/bench).
find_package(Boost 1.74 REQUIRED COMPONENTS system)
add_executable(server_load server_load.cpp)
target_link_libraries(server_load PRIVATE Boost::system nlohmann_json::nlohmann_json Threads::Threads)
