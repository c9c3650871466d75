# install.cmake: libtaxis as a library others link, and what
# `cmake --install` puts under the prefix (GNUInstallDirs):
#   bin/taxis                            the command
#   lib/libtaxis.so.1.0.0, .so.1, .so    the library (SONAME libtaxis.so.1;
#                                        lib/x86_64-linux-gnu for the prefix /usr)
#   lib/libtaxis.a                       the same objects, static
#   include/taxis/*.h                    the public headers (libtaxis.so
#                                        exports what they declare, only)
#   lib/pkgconfig/taxis.pc               pkg-config --cflags --libs taxis
#   lib/cmake/taxis/                     find_package(taxis): taxis::taxis
#   share/man/man1/taxis.1               the manual (from the --help texts)
#   share/bash-completion/completions/taxis
#   share/doc/taxis/                     README, LICENSE, docs/*.md,
#                                        bench/HISTORY.md, and links to the
#                                        scenes and examples below, so that
#                                        the docs' relative links resolve
#   share/taxis/scenes/, examples/       the scenes (default.yaml, the
#                                        paper's) and the example programs
#   lib/python3/dist-packages/taxis/     the Python package (python/taxis;
#                                        lib/python3.X/dist-packages but for
#                                        the prefix /usr: TAXIS_PYTHON_DIR)
# An installed taxis finds its libraries by RPATH $ORIGIN/../lib, and
# taxis.pc's Libs carry -Wl,-rpath to its libdir, so neither the command
# nor a program built with pkg-config needs LD_LIBRARY_PATH in any prefix
# (except /usr, where the loader looks anyway).
# and the .deb: cpack -G DEB in a build folder configured with
# -DCMAKE_INSTALL_PREFIX=/usr (or its `package` target).
#
# libtaxis is the core (model, scene, CSV output) and, unless
# TAXIS_CORE_ONLY, the renderer, PNG I/O and the video writer: the objects
# of every taxis_part() of CMakeLists.txt.

get_property(TAXIS_PART_OBJS GLOBAL PROPERTY TAXIS_PARTS)

add_library(taxis_shared SHARED)
add_library(taxis_static STATIC)
foreach(lib taxis_shared taxis_static)
  # (the objects of directly linked object libraries go into the library;
  # for the static one the dependencies stay private: pkg-config --static
  # and the CMake package name them)
  target_link_libraries(${lib} PRIVATE ${TAXIS_PART_OBJS})
  target_include_directories(${lib} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${lib} PROPERTIES OUTPUT_NAME taxis)
endforeach()
set_target_properties(taxis_shared PROPERTIES EXPORT_NAME taxis
  VERSION ${TAXIS_LIB_VERSION} SOVERSION ${TAXIS_SOVERSION})
# libtaxis.so exports the public API only: the functions marked TAXIS_API
# in include/taxis/ (the objects are compiled with hidden visibility,
# CMakeLists.txt); the library's own functions stay local to it. (The
# command and the tests link the static parts, which keep every symbol.)
# the build tree's alias, spelt as an installed package's
add_library(taxis::taxis ALIAS taxis_shared)

set(TAXIS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/taxis)
set(TAXIS_LIB_TARGETS taxis_shared)
install(TARGETS taxis_shared EXPORT taxisTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS taxis_static ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET taxis)
  install(TARGETS taxis RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# RPATH of the installed programs: their own prefix's library folder,
# wherever the prefix is moved (a system prefix needs none).
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  file(RELATIVE_PATH _taxis_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
  foreach(t taxis taxis_shared)
    if(TARGET ${t})
      set_target_properties(${t} PROPERTIES INSTALL_RPATH "$ORIGIN/${_taxis_bin_to_lib}")
    endif()
  endforeach()
  set(TAXIS_PC_RPATH " -Wl,-rpath,\${libdir}")
else()
  set(TAXIS_PC_RPATH "")
endif()
if(TAXIS_CORE_ONLY)
  # no renderer in the library: no header that declares it
  install(DIRECTORY include/taxis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h" PATTERN "render.h" EXCLUDE)
else()
  install(DIRECTORY include/taxis DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
    FILES_MATCHING PATTERN "*.h")
endif()

# CMake package: taxisTargets.cmake (taxis::taxis), taxisConfig.cmake,
# taxisConfigVersion.cmake. Relocatable: the paths are relative to the
# package's own folder.
install(EXPORT taxisTargets NAMESPACE taxis:: DESTINATION ${TAXIS_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/taxisConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/taxisConfig.cmake INSTALL_DESTINATION ${TAXIS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/taxisConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/taxisConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/taxisConfigVersion.cmake DESTINATION ${TAXIS_CMAKE_DIR})

# pkg-config: prefix relative to the .pc file, so a moved prefix still works
file(RELATIVE_PATH TAXIS_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" TAXIS_PC_TO_PREFIX "${TAXIS_PC_TO_PREFIX}")
configure_file(${CMAKE_CURRENT_LIST_DIR}/taxis.pc.in ${CMAKE_CURRENT_BINARY_DIR}/taxis.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/taxis.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

install(FILES tools/taxis.bash-completion DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME taxis)
install(FILES README.md CONVENTIONS.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES bench/HISTORY.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/bench)
# The scenes to start from and the examples to build, and the doc folder's
# links to them (README.md links scenes/paper/README.md, examples/embed.c).
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/taxis/scenes)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/taxis/examples)
file(RELATIVE_PATH _taxis_doc_to_data "/${CMAKE_INSTALL_DOCDIR}" "/${CMAKE_INSTALL_DATADIR}/taxis")
foreach(d scenes examples)
  install(CODE "file(CREATE_LINK \"${_taxis_doc_to_data}/${d}\"
    \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DOCDIR}/${d}\" SYMBOLIC)")
endforeach()
# (and back: scenes/paper/README.md links ../../docs/MODEL.md)
file(RELATIVE_PATH _taxis_data_to_doc "/${CMAKE_INSTALL_DATADIR}/taxis" "/${CMAKE_INSTALL_DOCDIR}/docs")
install(CODE "file(CREATE_LINK \"${_taxis_data_to_doc}\"
  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/taxis/docs\" SYMBOLIC)")

# The man page, when the command is built: generated from the same help
# texts as `taxis COMMAND --help` (src/cli/help.c) by taxis_manpage.
if(TARGET taxis_manpage)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/taxis.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

# The Python package (python/, docs/PYTHON.md), with _installed.py naming
# the library installed with it by a path relative to the package, so that
# the prefix may move. Where Debian's python3 looks: lib/python3/dist-packages
# under /usr, lib/python3.X/dist-packages under /usr/local (and any other
# prefix, which then goes on PYTHONPATH).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_taxis_pydir lib/python3/dist-packages)
else()
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_FOUND)
    set(_taxis_pydir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
  else()
    set(_taxis_pydir lib/python3/dist-packages)
  endif()
endif()
set(TAXIS_PYTHON_DIR ${_taxis_pydir} CACHE PATH "Where cmake --install puts the Python package (relative: under the prefix)")
file(RELATIVE_PATH _taxis_py_to_lib "/${TAXIS_PYTHON_DIR}/taxis" "/${CMAKE_INSTALL_LIBDIR}")
string(REGEX REPLACE "/$" "" _taxis_py_to_lib "${_taxis_py_to_lib}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_installed.py
  CONTENT "# written by cmake --install: libtaxis installed with this package, relative to it\nLIBRARY = \"${_taxis_py_to_lib}/$<TARGET_SONAME_FILE_NAME:taxis_shared>\"\n")
install(DIRECTORY python/taxis DESTINATION ${TAXIS_PYTHON_DIR} PATTERN __pycache__ EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_installed.py
  DESTINATION ${TAXIS_PYTHON_DIR}/taxis RENAME _installed.py)

# --- the .deb ---------------------------------------------------------------
# A Debian package installs under /usr, its libraries into the multiarch
# folder (lib/x86_64-linux-gnu), which is what GNUInstallDirs chooses for
# the prefix /usr: the build that is packaged is configured with
# -DCMAKE_INSTALL_PREFIX=/usr, as a distribution builds it. cpack refuses
# any other build (cmake/cpack_check.cmake): its library folder was chosen
# for another prefix.
set(CPACK_TAXIS_INSTALL_PREFIX ${CMAKE_INSTALL_PREFIX})
set(CPACK_TAXIS_LIBDIR ${CMAKE_INSTALL_LIBDIR})
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_LIST_DIR}/cpack_check.cmake)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME taxis)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "taxis developers <taxis@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "agent-particle taxis aggregation (Dembele & Cambier 2012), simulated and rendered headless")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_LICENSE GPL-3+)
# the run-time libraries, found by dpkg-shlibdeps from what the binaries link
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# fonts-dejavu-core: the overlays' default font, found at run time
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core")
include(CPack)
