# Checkpoints, --resume and --force end to end (label cli).
if(TARGET taxis)
  foreach(c resume refuse force)
    add_test(NAME resume_${c} COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/resume_test.sh $<TARGET_FILE:taxis> ${c})
    set_tests_properties(resume_${c} PROPERTIES LABELS cli TIMEOUT 300)
  endforeach()
endif()
