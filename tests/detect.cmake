# detect: the Hopfield network of agents (docs/MODEL.md section 6), unit tests.
add_executable(test_detect tests/test_detect.c)
target_link_libraries(test_detect PRIVATE taxis_core)
add_test(NAME detect COMMAND test_detect)
set_tests_properties(detect PROPERTIES LABELS unit)
