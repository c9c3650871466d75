# cpack_check.cmake: read by cpack before it packages (CPACK_PROJECT_CONFIG_FILE).
# The .deb puts the files under /usr, at the places the build chose for its
# own prefix: only a build configured for /usr has them where Debian
# expects them (the libraries in lib/<multiarch>, install.cmake).
if(CPACK_GENERATOR STREQUAL "DEB" AND NOT CPACK_TAXIS_INSTALL_PREFIX MATCHES "^/usr/?$")
  message(FATAL_ERROR "taxis: the .deb installs under /usr, but this build was configured for "
    "${CPACK_TAXIS_INSTALL_PREFIX} (libraries in ${CPACK_TAXIS_LIBDIR}): configure a build with "
    "-DCMAKE_INSTALL_PREFIX=/usr and run cpack there")
endif()
