# Checkpoints, --resume and --force end to end (labels cli and resume);
# the movie's bytes for any thread count or CPU affinity (video too).
if(TARGET taxis)
  foreach(c resume refuse force message paths)
    add_test(NAME resume_${c} COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/resume_test.sh $<TARGET_FILE:taxis> ${c})
    set_tests_properties(resume_${c} PROPERTIES LABELS "cli;resume" TIMEOUT 300)
  endforeach()
  add_test(NAME resume_movie_threads COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/resume_test.sh $<TARGET_FILE:taxis> threads)
  set_tests_properties(resume_movie_threads PROPERTIES LABELS "cli;resume;video" TIMEOUT 300)
endif()
