# The paper's figures and tables regenerate: scenes/paper/reproduce.sh
# --quick (label paper; a few minutes on two cores).
if(TARGET taxis)
  find_program(TAXIS_PDFTOTEXT pdftotext)
  if(TAXIS_PDFTOTEXT)
    add_test(NAME paper_reproduce COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/paper_test.sh
             ${CMAKE_CURRENT_LIST_DIR}/.. $<TARGET_FILE:taxis>)
    set_tests_properties(paper_reproduce PROPERTIES LABELS paper TIMEOUT 1200)
  endif()
endif()
