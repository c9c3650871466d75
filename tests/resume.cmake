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

# The run folder's table names every file a run writes, and --force
# removes exactly those (src/io/runfiles.h).
if(TARGET taxis)
  add_executable(test_runfiles tests/test_runfiles.c)
  target_include_directories(test_runfiles PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
  target_link_libraries(test_runfiles PRIVATE taxis_core)
  add_test(NAME runfiles COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/runfiles_test.sh $<TARGET_FILE:taxis>
           $<TARGET_FILE:test_runfiles>)
  set_tests_properties(runfiles PROPERTIES LABELS "cli;resume" TIMEOUT 300)
endif()
