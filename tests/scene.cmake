# scene: YAML loading, validation messages, --set, write/load round trip.
add_executable(test_scene tests/test_scene.c)
target_link_libraries(test_scene PRIVATE taxis_core)
target_include_directories(test_scene PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
add_test(NAME scene COMMAND test_scene)
set_tests_properties(scene PROPERTIES LABELS unit)
