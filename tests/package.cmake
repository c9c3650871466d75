# package: taxis as a package (label install) and the command line a person
# expects (label cli). install_test.sh: the installed layout, a standalone
# install that runs and draws with its source and build deleted, the .deb;
# package_cli.sh: every --help and the man page, --version, the misspelt-key
# suggestion, the --reference cases, the bash completion.
if(TARGET taxis)
  set(_inst ${CMAKE_CURRENT_LIST_DIR}/install_test.sh)
  add_test(NAME install_layout COMMAND bash ${_inst} layout ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  # (install_layout and install_deb both install from this build tree: one at a time)
  set_tests_properties(install_layout PROPERTIES LABELS install FIXTURES_SETUP taxis_installed
    RESOURCE_LOCK taxis_build_install)
  add_test(NAME install_standalone COMMAND bash ${_inst} standalone ${CMAKE_SOURCE_DIR}
    ${CMAKE_BINARY_DIR} $<TARGET_FILE:taxis>)
  # (install_standalone's build is configured for /usr, as a distribution
  # builds: its .deb is the one install_deb checks)
  set_tests_properties(install_standalone PROPERTIES LABELS install TIMEOUT 900
    ENVIRONMENT "TAXIS_GL_BACKEND=" FIXTURES_SETUP taxis_deb)
  add_test(NAME install_prefix COMMAND bash ${_inst} prefix ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(install_prefix PROPERTIES LABELS install TIMEOUT 600
    RESOURCE_LOCK taxis_build_install)
  add_test(NAME install_deb COMMAND bash ${_inst} deb ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(install_deb PROPERTIES LABELS install TIMEOUT 600
    FIXTURES_REQUIRED taxis_deb RESOURCE_LOCK taxis_build_install)

  foreach(c help version keys reference completion)
    add_test(NAME cli_package_${c} COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/package_cli.sh
      $<TARGET_FILE:taxis> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${c})
    set_tests_properties(cli_package_${c} PROPERTIES LABELS cli TIMEOUT 300
      ENVIRONMENT "TAXIS_GL_BACKEND=")
  endforeach()
endif()

# examples/embed.c, the smallest program against libtaxis, built three ways
# (label install): in this build tree against taxis::taxis, and against the
# prefix install_layout installed, through pkg-config (shared and static)
# and through find_package(taxis).
add_executable(embed examples/embed.c)
target_link_libraries(embed PRIVATE taxis::taxis)
set(_emb ${CMAKE_CURRENT_LIST_DIR}/embed_test.sh)
add_test(NAME embed_tree COMMAND bash ${_emb} tree ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} $<TARGET_FILE:embed>)
if(TARGET taxis)   # (the full build's install_layout makes the prefix)
  if(TAXIS_SANITIZE)
    set(_xflags "-fsanitize=address,undefined")
  else()
    set(_xflags "")
  endif()
  add_test(NAME embed_pkgconfig COMMAND bash ${_emb} pkgconfig ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} "" "${_xflags}")
  add_test(NAME embed_cmake COMMAND bash ${_emb} cmake ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} "" "${_xflags}")
endif()
set_tests_properties(embed_tree PROPERTIES LABELS install TIMEOUT 300)
if(TARGET taxis)
  set_tests_properties(embed_pkgconfig embed_cmake PROPERTIES LABELS install TIMEOUT 300
    FIXTURES_REQUIRED taxis_installed)
endif()

# libtaxis.so exports its public API only (label install): at most 70
# symbols, all taxis_, exactly the TAXIS_API functions of include/taxis/.
add_test(NAME exports COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/exports_check.sh $<TARGET_FILE:taxis_shared>
  ${CMAKE_SOURCE_DIR})
set_tests_properties(exports PROPERTIES LABELS install)

# examples/behaviour.c: a rule of one's own through taxis_sim_add_velocity.
add_executable(behaviour examples/behaviour.c)
target_link_libraries(behaviour PRIVATE taxis::taxis m)
add_test(NAME behaviour_example COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/behaviour_example_test.sh
  ${CMAKE_SOURCE_DIR} $<TARGET_FILE:behaviour>)
set_tests_properties(behaviour_example PROPERTIES LABELS install TIMEOUT 300)
