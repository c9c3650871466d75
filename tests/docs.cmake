# docs: the repository's documentation stands on its own (no path to notes
# outside it) and docs/MODEL.md's file:function references exist.
add_test(NAME docs_check COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/docs_check.sh ${CMAKE_CURRENT_LIST_DIR}/..)
set_tests_properties(docs_check PROPERTIES LABELS docs)
