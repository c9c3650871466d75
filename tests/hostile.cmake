# hostile: what careless or hostile input does to the scene loader, the init
# CSV reader and the core (tests/test_hostile.c), label unit.
add_executable(test_hostile tests/test_hostile.c)
target_include_directories(test_hostile PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_hostile PRIVATE taxis_core)
add_test(NAME hostile COMMAND test_hostile)
set_tests_properties(hostile PROPERTIES LABELS unit TIMEOUT 120)
