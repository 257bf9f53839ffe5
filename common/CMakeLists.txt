# screener_common: status, catalogue, corpus formats, CHAT reader, question
# mapping, import pipeline, stats, progress. Depends on nothing of ours.
screener_library(screener_common
  DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS OpenSSL::Crypto spdlog::spdlog)
# Only the file that needs the schema path gets it (the other objects stay the
# same across checkouts, which keeps compiler caches warm).
set_source_files_properties(catalogue.cpp PROPERTIES
  COMPILE_DEFINITIONS SCREENER_SCHEMA_DIR_DEFAULT="${SCREENER_SCHEMA_DIR}")

add_subdirectory(api)
