# Checkpoints of the core: save, load, go on to the same bits; refusals.
add_executable(test_checkpoint tests/test_checkpoint.c)
target_include_directories(test_checkpoint PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_checkpoint PRIVATE taxis_core)
add_test(NAME checkpoint COMMAND test_checkpoint)
set_tests_properties(checkpoint PROPERTIES LABELS unit TIMEOUT 120)
