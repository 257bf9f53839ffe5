# `cmake --install build [--prefix P]`: the three binaries in P/bin, the
# libtorch plugin in P/lib/screener; the schema
# and the clinician's page in P/share/screener/{schema,web}, where installed
# binaries look first (common/catalogue.h, ShippedDir); the docs; and, made
# at build time from the binaries themselves, bash completions
# (`BINARY completion bash`) and man pages (help2man on `--help` and
# `--version`, when help2man is installed).
include(GNUInstallDirs)
set(_bins screener screener-lab screener-server)
install(TARGETS ${_bins} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The libtorch plugin, where the binaries look for it (common/torch_plugin.h:
# <bin>/../lib/screener; a private library, so not the multiarch libdir).
install(TARGETS screener_torch LIBRARY DESTINATION lib/screener)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/schema/ DESTINATION ${CMAKE_INSTALL_DATADIR}/screener/schema)
install(DIRECTORY ${CMAKE_BINARY_DIR}/web/ DESTINATION ${CMAKE_INSTALL_DATADIR}/screener/web
        OPTIONAL)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

find_program(HELP2MAN help2man)
set(_generated)
foreach(bin ${_bins})
  set(_completion ${CMAKE_BINARY_DIR}/completions/${bin})
  add_custom_command(OUTPUT ${_completion}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/completions
    COMMAND sh -c "\"$1\" completion bash > \"$2\"" _ $<TARGET_FILE:${bin}> ${_completion}
    DEPENDS ${bin} VERBATIM)
  list(APPEND _generated ${_completion})
  install(FILES ${_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
  if(HELP2MAN)
    set(_man ${CMAKE_BINARY_DIR}/man/${bin}.1)
    add_custom_command(OUTPUT ${_man}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section=1
              --name=${bin} --output=${_man} $<TARGET_FILE:${bin}>
      DEPENDS ${bin} VERBATIM)
    list(APPEND _generated ${_man})
    install(FILES ${_man} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()
endforeach()
add_custom_target(screener_shell_files ALL DEPENDS ${_generated})
if(NOT HELP2MAN)
  message(STATUS "help2man not found: no man pages (apt-get install help2man)")
endif()
