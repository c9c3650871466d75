# Unit tests of the simulation core (no GL, no libav).
add_executable(test_model tests/test_model.c)
target_include_directories(test_model PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_model PRIVATE taxis_core)
add_test(NAME model COMMAND test_model)
set_tests_properties(model PROPERTIES LABELS unit)

# The two readings of the netlogo deposit (signal.deposit).
add_executable(test_deposit tests/test_deposit.c)
target_link_libraries(test_deposit PRIVATE taxis_core)
add_test(NAME deposit COMMAND test_deposit)
set_tests_properties(deposit PROPERTIES LABELS unit)

# A snapshot cut to a window of the domain (render.view).
add_executable(test_view tests/test_view.c)
target_link_libraries(test_view PRIVATE taxis_core)
add_test(NAME view COMMAND test_view)
set_tests_properties(view PROPERTIES LABELS unit)
