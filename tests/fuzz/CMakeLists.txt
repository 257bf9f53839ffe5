# libFuzzer harnesses (SCREENER_FUZZ=ON only; docs/reliability.md). Each
# tests/fuzz/NAME_fuzzer.cpp is the executable fuzz_NAME, with its seed corpus
# in tests/fuzz/corpus/NAME/ and, when present, the dictionary
# tests/fuzz/NAME.dict. scripts/fuzz runs them; the ctest label `fuzz` replays
# every corpus (each input once, no mutation): the regression check.

# screener_fuzzer(NAME LIBRARIES...)
function(screener_fuzzer name)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE SCREENER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

screener_fuzzer(transcript_line screener_common)
screener_fuzzer(chat screener_common)
screener_fuzzer(labels screener_common)
screener_fuzzer(catalogue screener_common)
screener_fuzzer(lexical_categories screener_text)
screener_fuzzer(lexical_encoder screener_text)
screener_fuzzer(wordpiece screener_text)
screener_fuzzer(encoding_cache screener_text)
screener_fuzzer(binary_readers screener_agent)
screener_fuzzer(api_requests screener_api)
screener_fuzzer(api_handle screener_server nlohmann_json::nlohmann_json)
screener_fuzzer(fasttext_bin screener_text)
screener_fuzzer(bundle_manifest screener_runtime)
