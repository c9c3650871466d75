# docs: the repository's documentation stands on its own (no path to notes
# outside it) and docs/MODEL.md's file:function references exist.
add_test(NAME docs_check COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/docs_check.sh ${CMAKE_CURRENT_LIST_DIR}/..)
set_tests_properties(docs_check PROPERTIES LABELS docs)

# format: the C sources laid out as .clang-format says (clang-format 14,
# which tools/deps.sh --test installs; its layout differs between versions, so no
# other version stands in for it).
find_program(TAXIS_CLANG_FORMAT clang-format-14)
if(TAXIS_CLANG_FORMAT)
  add_test(NAME format_check COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/format_check.sh ${TAXIS_CLANG_FORMAT} ${CMAKE_CURRENT_LIST_DIR}/..)
  set_tests_properties(format_check PROPERTIES LABELS docs)
endif()

# readme: every ./build/taxis command of the README's code blocks runs as
# written in a scratch copy; a line showing an error exits as it says.
if(TARGET taxis)
  add_test(NAME readme_commands COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/readme_test.sh
           ${CMAKE_CURRENT_LIST_DIR}/.. ${CMAKE_BINARY_DIR})
  set_tests_properties(readme_commands PROPERTIES LABELS "docs;cli" TIMEOUT 900)
endif()

# layers: src/'s folders include only downward (tests/layers_check.sh).
add_test(NAME layers_check COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/layers_check.sh ${CMAKE_CURRENT_LIST_DIR}/..)
set_tests_properties(layers_check PROPERTIES LABELS docs)
