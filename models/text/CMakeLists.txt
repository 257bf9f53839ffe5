# screener_text: encoders (counts, lexical, fastText), tokenizers, the
# encoding cache. Plain C++ (fastText's library, no libtorch).
screener_library(screener_text
  DEPS screener_common
  PRIVATE_DEPS spdlog::spdlog ${FASTTEXT_LIBRARY} Threads::Threads)
set_source_files_properties(lexical_encoder.cpp PROPERTIES
  COMPILE_DEFINITIONS SCREENER_SCHEMA_DIR_DEFAULT="${SCREENER_SCHEMA_DIR}")
