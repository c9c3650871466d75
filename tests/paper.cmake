# The paper's figures and tables regenerate: scenes/paper/reproduce.sh
# --quick (label paper; a few minutes on two cores). Not in a sanitized
# build, whose Debug code runs it many times slower: every path it takes
# is run under the sanitizers by the cli, golden, figure and sweep tests.
if(TARGET taxis AND NOT TAXIS_SANITIZE)
  find_program(TAXIS_PDFTOTEXT pdftotext)
  if(TAXIS_PDFTOTEXT)
    add_test(NAME paper_reproduce COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/paper_test.sh
             ${CMAKE_CURRENT_LIST_DIR}/.. $<TARGET_FILE:taxis>)
    set_tests_properties(paper_reproduce PROPERTIES LABELS paper TIMEOUT 1200)
  endif()
endif()
