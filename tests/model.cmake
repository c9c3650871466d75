# Unit tests of the simulation core (no GL, no libav), one program a module
# (groups: the density groups and the ARI of series.csv).
foreach(m kernel neighbours signal sim groups team)
  add_executable(test_${m} tests/test_${m}.c)
  target_include_directories(test_${m} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
  target_link_libraries(test_${m} PRIVATE taxis_core)
  add_test(NAME ${m} COMMAND test_${m})
  set_tests_properties(${m} PROPERTIES LABELS unit)
endforeach()

# The two readings of the netlogo deposit (signal.deposit).
add_executable(test_deposit tests/test_deposit.c)
target_include_directories(test_deposit PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_deposit PRIVATE taxis_core)
add_test(NAME deposit COMMAND test_deposit)
set_tests_properties(deposit PROPERTIES LABELS unit)

# The velocity hooks (taxis_sim_add_velocity).
add_executable(test_velocity tests/test_velocity.c)
target_include_directories(test_velocity PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_velocity PRIVATE taxis_core)
add_test(NAME velocity COMMAND test_velocity)
set_tests_properties(velocity PROPERTIES LABELS unit)

# behaviour.prefer, the joins, their resume and refusals.
add_executable(test_behaviour tests/test_behaviour.c)
target_include_directories(test_behaviour PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
target_link_libraries(test_behaviour PRIVATE taxis_core)
add_test(NAME behaviour COMMAND test_behaviour)
set_tests_properties(behaviour PROPERTIES LABELS unit)
