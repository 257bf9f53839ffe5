# Unity (jumbo) builds: the listed targets compile their sources in batches
# of 8 per translation unit, so the heavy headers (libtorch, nlohmann-json,
# CLI11, Boost, GoogleTest) are parsed and their templates instantiated once
# per batch instead of once per file. Measured on the 2-core VM with the
# compiler cache off: screener_lab's 14 files took 213 s of CPU one by one and
# 62 s in two batches (docs/benchmarks.md, "Build and test times").
#
# A target is listed only when its files compile together: helpers in
# anonymous namespaces must not share a name across the files of one target
# (the compiler refuses a clash; an overload that would silently win is the
# risk to watch, which the target's tests cover). Files that cannot join get
# SKIP_UNITY_BUILD_INCLUSION. compile_commands.json then lists the batches,
# not the files, so scripts/lint makes a per-file database of its own
# (build/lint-db, SCREENER_UNITY=OFF).
# SCREENER_UNITY=OFF builds every file on its own.
set(_screener_unity_targets
    screener_common screener_api screener_text screener_cohort screener_learn screener_agent
    screener_runtime screener_torch_impl screener_trainer screener_lab screener_store
    screener_server screener_client screener_eval
    unit_client unit_models_agent unit_models_cohort unit_models_runtime unit_models_text
    unit_models_trainer unit_server unit_server_store
    unit_common unit_models_learn unit_models_eval)
if(SCREENER_UNITY)
  foreach(_t ${_screener_unity_targets})
    if(TARGET ${_t})
      set_target_properties(${_t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
      # gcc takes a batch's included .cpp for a header and then warns of every
      # class whose member has a type from the file's anonymous namespace.
      target_compile_options(${_t} PRIVATE -Wno-subobject-linkage)
    endif()
  endforeach()
endif()
