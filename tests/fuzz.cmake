# libFuzzer harnesses (tests/fuzz/, label fuzz: scene, csv, png, sweep, checkpoint), built with -DTAXIS_FUZZ=ON
# and clang. Each test is a short smoke run from the checked-in seeds and
# dictionary; a long campaign is the same binary with more time:
#   BUILD/fuzz_scene -artifact_prefix=BUILD/ -dict=tests/fuzz/scene.dict CORPUS tests/fuzz/corpus/scene
if(TAXIS_FUZZ)
  set(TAXIS_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz smoke test runs")
  set(_fz ${CMAKE_CURRENT_LIST_DIR}/fuzz)
  set(_fuzz_targets scene csv checkpoint)
  set(fuzz_scene_libs taxis_core)
  set(fuzz_csv_libs taxis_core)
  set(fuzz_checkpoint_libs taxis_core)
  if(TARGET taxis_image)
    list(APPEND _fuzz_targets png)
    set(fuzz_png_libs taxis_image)
  endif()
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/../src/sweep/sweepfile.c AND TARGET taxis)
    list(APPEND _fuzz_targets sweep)
    set(fuzz_sweep_libs taxis_core)
    set(fuzz_sweep_src ${CMAKE_CURRENT_LIST_DIR}/../src/sweep/sweepfile.c)
  endif()
  add_custom_target(fuzz_targets)
  foreach(t ${_fuzz_targets})
    add_executable(fuzz_${t} ${_fz}/fuzz_${t}.c ${fuzz_${t}_src})
    target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src ${CMAKE_CURRENT_LIST_DIR})
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_${t}_libs})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${t})
    set(_corpus ${CMAKE_BINARY_DIR}/fuzz-corpus/${t})
    add_test(NAME fuzz_${t} COMMAND sh -c
      "mkdir -p '${_corpus}' && exec '$<TARGET_FILE:fuzz_${t}>' -artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/fuzz-artifacts-' -max_total_time=${TAXIS_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 -dict='${_fz}/${t}.dict' '${_corpus}' '${_fz}/corpus/${t}'")
    set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  endforeach()
  # fuzz_checkpoint's seeds are real checkpoints of its scene: once the
  # format changes they are refused before any value is read (the fuzzer
  # then explores the refusal alone), so the checked-in ones must be what
  # the harness writes today (TAXIS_FUZZ_SEED_OUT=DIR; copy them over)
  set(_seeds ${CMAKE_BINARY_DIR}/fuzz-seeds/checkpoint)
  add_test(NAME fuzz_checkpoint_seeds COMMAND sh -c
    "rm -rf '${_seeds}' && mkdir -p '${_seeds}' && TAXIS_FUZZ_SEED_OUT='${_seeds}' '$<TARGET_FILE:fuzz_checkpoint>' -runs=0 '${_seeds}' > /dev/null 2>&1 && \
     for f in step0 step4 step8; do cmp '${_seeds}/'$f '${_fz}/corpus/checkpoint/'$f || { echo \"stale seed $f: cp ${_seeds}/* ${_fz}/corpus/checkpoint/\"; exit 1; }; done")
  set_tests_properties(fuzz_checkpoint_seeds PROPERTIES LABELS fuzz TIMEOUT 60)
  # tools/fuzz.sh itself: a short campaign into this build, then the source
  # coverage of its corpus (a build of its own, under the test's folder)
  if(TARGET fuzz_sweep)
    set(_tool ${CMAKE_BINARY_DIR}/fuzz-tool)
    add_test(NAME fuzz_tool COMMAND sh -c
      "rm -rf '${_tool}' '${CMAKE_BINARY_DIR}/campaign/sweep' && mkdir -p '${_tool}' && cd '${_tool}' && \
       '${CMAKE_CURRENT_LIST_DIR}/../tools/fuzz.sh' campaign sweep 3000 '${CMAKE_BINARY_DIR}' > campaign.txt && \
       cat campaign.txt && grep -Eq '^fuzz_sweep: 3000 executions in [0-9]+ s, 0 findings, edges [0-9]+ -> [0-9]+, corpus [0-9]+ files' campaign.txt && \
       '${CMAKE_CURRENT_LIST_DIR}/../tools/fuzz.sh' coverage sweep '${CMAKE_BINARY_DIR}/campaign/sweep/corpus' > coverage.txt && \
       cat coverage.txt && grep -Eq 'sweepfile[.]c +[0-9]+ +[0-9]+ +([5-9][0-9]|100)[.][0-9]+%' coverage.txt")
    set_tests_properties(fuzz_tool PROPERTIES LABELS fuzz TIMEOUT 600)
  endif()
endif()
