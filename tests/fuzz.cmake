# libFuzzer harnesses (tests/fuzz/, label fuzz), built with -DTAXIS_FUZZ=ON
# and clang. Each test is a short smoke run from the checked-in seeds and
# dictionary; a long campaign is the same binary with more time:
#   BUILD/fuzz_scene -dict=tests/fuzz/scene.dict CORPUS tests/fuzz/corpus/scene
if(TAXIS_FUZZ)
  set(TAXIS_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz smoke test runs")
  set(_fz ${CMAKE_CURRENT_LIST_DIR}/fuzz)
  set(_fuzz_targets scene csv)
  set(fuzz_scene_libs taxis_core)
  set(fuzz_csv_libs taxis_core)
  if(TARGET taxis_image)
    list(APPEND _fuzz_targets png)
    set(fuzz_png_libs taxis_image)
  endif()
  foreach(t ${_fuzz_targets})
    add_executable(fuzz_${t} ${_fz}/fuzz_${t}.c)
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_${t}_libs})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set(_corpus ${CMAKE_BINARY_DIR}/fuzz-corpus/${t})
    add_test(NAME fuzz_${t} COMMAND sh -c
      "mkdir -p '${_corpus}' && exec '$<TARGET_FILE:fuzz_${t}>' -max_total_time=${TAXIS_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 -dict='${_fz}/${t}.dict' '${_corpus}' '${_fz}/corpus/${t}'")
    set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
endif()
