# Checkpoints of the core: save, load, go on to the same bits; refusals.
add_executable(test_checkpoint tests/test_checkpoint.c)
target_include_directories(test_checkpoint PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_checkpoint PRIVATE taxis_core)
add_test(NAME checkpoint COMMAND test_checkpoint)
set_tests_properties(checkpoint PROPERTIES LABELS unit TIMEOUT 120)
# a checkpoint's values checked as a scene's keys are (issue: crafted
# fields with right checksums)
add_executable(test_checkpoint_fields tests/test_checkpoint_fields.c)
target_include_directories(test_checkpoint_fields PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_checkpoint_fields PRIVATE taxis_core)
add_test(NAME checkpoint_fields COMMAND test_checkpoint_fields)
set_tests_properties(checkpoint_fields PROPERTIES LABELS "unit;harden" TIMEOUT 120)
