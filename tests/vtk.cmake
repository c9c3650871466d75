# VTK output read back with VTK's own Python readers (python3-vtk9, which
# tools/deps.sh --test installs; Debian's python, where the package puts it).
if(TARGET taxis)
  find_program(TAXIS_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME vtk_readback COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/vtk_test.sh
           $<TARGET_FILE:taxis> ${TAXIS_DEBIAN_PYTHON})
  set_tests_properties(vtk_readback PROPERTIES LABELS cli TIMEOUT 120)
endif()
