# `cpack --config build/CPackConfig.cmake`: a Debian package of what
# `cmake --install` installs (cmake/install.cmake), under /usr, so that the
# binaries find /usr/share/screener (ShippedDir). Its Depends line is
# computed by dpkg-shlibdeps from the binaries' shared libraries (Debian 12's
# libtorch, OpenBLAS, SQLite...), so it cannot drift from what they link.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME screener)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "Screener maintainers <screener@screener.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "screening for mild cognitive impairment through a short conversation")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "screener-server (the HTTP/JSON screening service and the clinician's page),\n\
the screener client and the screener-lab training and evaluation tool.")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
include(CPack)
