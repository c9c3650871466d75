# Unit tests of the simulation core (no GL, no libav).
add_executable(test_model tests/test_model.c)
target_include_directories(test_model PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_model PRIVATE taxis_core)
add_test(NAME model COMMAND test_model)
set_tests_properties(model PROPERTIES LABELS unit)
