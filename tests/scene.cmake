# scene: YAML loading, validation messages, --set, write/load round trip.
add_executable(test_scene tests/test_scene.c)
target_link_libraries(test_scene PRIVATE taxis_core)
target_include_directories(test_scene PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
add_test(NAME scene COMMAND test_scene)
set_tests_properties(scene PROPERTIES LABELS unit)

# The scene through its public header only, against libtaxis.so: set/get
# by key, the --set messages, get = the resolved YAML, on the shipped scenes.
add_executable(test_scene_api tests/test_scene_api.c)
target_link_libraries(test_scene_api PRIVATE taxis::taxis PkgConfig::YAML)
target_include_directories(test_scene_api PRIVATE ${CMAKE_CURRENT_LIST_DIR})
file(GLOB_RECURSE TAXIS_SHIPPED_SCENES ${CMAKE_CURRENT_LIST_DIR}/../scenes/*.yaml)
# sweep files (a top-level `scene:` key) are not scenes
foreach(f ${TAXIS_SHIPPED_SCENES})
  file(STRINGS ${f} _sweep_line REGEX "^scene:")
  if(_sweep_line)
    list(REMOVE_ITEM TAXIS_SHIPPED_SCENES ${f})
  endif()
endforeach()
list(SORT TAXIS_SHIPPED_SCENES)
add_test(NAME scene_api COMMAND test_scene_api ${TAXIS_SHIPPED_SCENES})
set_tests_properties(scene_api PROPERTIES LABELS unit)

# docs/SCENE.md against the key table: a row a key, the table's defaults,
# and every bounded key's range the one enforced.
add_executable(test_scene_doc tests/test_scene_doc.c)
target_link_libraries(test_scene_doc PRIVATE taxis_core)
target_include_directories(test_scene_doc PRIVATE ${CMAKE_CURRENT_LIST_DIR})
add_test(NAME scene_doc COMMAND test_scene_doc ${CMAKE_SOURCE_DIR}/docs/SCENE.md)
set_tests_properties(scene_doc PROPERTIES LABELS docs)
