# End-to-end tests of the taxis command line (label cli).
if(TARGET taxis)
  foreach(c errors run threads modules interrupt interrupt_big safety bounds faults memory)
    add_test(NAME cli_${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_test.sh $<TARGET_FILE:taxis> ${c})
    set_tests_properties(cli_${c} PROPERTIES LABELS cli TIMEOUT 400)
  endforeach()
endif()

# The tuned loops give their plain references' bytes (src/model/isa.h).
if(TARGET taxis)
  add_test(NAME isa_check COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/isa_check.sh $<TARGET_FILE:taxis>)
  set_tests_properties(isa_check PROPERTIES LABELS cli TIMEOUT 300)
endif()

# taxis figure as PNG (with --dpi: pHYs), PDF and SVG (text as text).
if(TARGET taxis)
  find_program(TAXIS_PDFTOTEXT pdftotext)
  if(TAXIS_PDFTOTEXT)
    add_test(NAME figure_formats COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/figure_formats_test.sh $<TARGET_FILE:taxis>)
    set_tests_properties(figure_formats PROPERTIES LABELS cli TIMEOUT 300)
  endif()
endif()

# Every row of the command line's table parses as the row says
# (src/cli/help.c, src/cli/options.c).
if(TARGET taxis)
  add_executable(test_options tests/test_options.c src/cli/options.c src/cli/help.c)
  target_include_directories(test_options PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src ${CMAKE_CURRENT_LIST_DIR}/../include)
  target_link_libraries(test_options PRIVATE m)
  add_test(NAME cli_options COMMAND test_options)
  set_tests_properties(cli_options PROPERTIES LABELS "cli;unit" TIMEOUT 60)
endif()
