# Golden tests (label golden): small scenes run with `taxis run --reference`
# against committed frames (tests/golden/ref/<scene>/), across thread counts
# and llvmpipe settings, and negative cases that must FAIL: `taxis diff` of
# hand-built snapshot pairs (golden_pairs) and a changed run. Outputs (actual
# frames, NNNNNN.diff.png, figure.diff.png) stay in BUILD/golden/<test>.
# Regenerate the references: tests/golden/update.sh BUILD_DIR, or
#   cmake --build BUILD_DIR --target golden-update
if(TARGET taxis AND TARGET taxis_gfx AND TARGET taxis_image)
  set(GOLDEN_SRC ${CMAKE_CURRENT_LIST_DIR}/golden)
  set(GOLDEN_OUT ${CMAKE_BINARY_DIR}/golden)
  set(GOLDEN_RUN ${CMAKE_COMMAND} -DTAXIS=$<TARGET_FILE:taxis>)

  # name scene threads LP_NUM_THREADS figure
  set(GOLDEN_RUNS
    "links_lp0 links 1 0 0"
    "links_lp1 links 1 1 0"
    "links_lp2 links 2 2 0"
    "density_t1 density 1 1 1"
    "density_t2 density 2 2 1"
    "threads_t1 threads 1 1 0"
    "threads_t2 threads 2 1 0"
    "disc_t1 disc 1 1 1"
    "disc_t2 disc 2 1 1"
    "structures_t1 structures 1 1 0"
    "structures_t2 structures 2 2 0"
    "paths_t1 paths 1 1 0"
    "paths_t2 paths 2 2 0")
  foreach(spec ${GOLDEN_RUNS})
    separate_arguments(spec)
    list(GET spec 0 name)
    list(GET spec 1 scene)
    list(GET spec 2 threads)
    list(GET spec 3 lp)
    list(GET spec 4 figure)
    add_test(NAME golden_${name} COMMAND ${GOLDEN_RUN}
      -DSCENE=${GOLDEN_SRC}/${scene}.yaml -DREF=${GOLDEN_SRC}/ref/${scene}
      -DOUT=${GOLDEN_OUT}/${name} -DTHREADS=${threads} -DFIGURE=${figure}
      -P ${GOLDEN_SRC}/run_golden.cmake)
    set_tests_properties(golden_${name} PROPERTIES LABELS golden TIMEOUT 120
      ENVIRONMENT "LP_NUM_THREADS=${lp};TAXIS_GL_BACKEND=")
  endforeach()

  # A run that differs only in the particle radius (0.004 -> 0.005) must fail.
  add_test(NAME golden_neg_run_radius COMMAND ${GOLDEN_RUN}
    -DSCENE=${GOLDEN_SRC}/links.yaml -DREF=${GOLDEN_SRC}/ref/links
    -DOUT=${GOLDEN_OUT}/neg_run_radius -DSET=render.particle_radius=0.005 -DEXPECT=fail
    -P ${GOLDEN_SRC}/run_golden.cmake)
  set_tests_properties(golden_neg_run_radius PROPERTIES LABELS golden TIMEOUT 120
    ENVIRONMENT "TAXIS_GL_BACKEND=")

  # Trails of 10 positions leave out every join of the paths frames (at
  # steps 11-19, drawn at step 30): the frames must fail.
  add_test(NAME golden_neg_paths_length COMMAND ${GOLDEN_RUN}
    -DSCENE=${GOLDEN_SRC}/paths.yaml -DREF=${GOLDEN_SRC}/ref/paths
    -DOUT=${GOLDEN_OUT}/neg_paths_length -DSET=render.paths_length=10 -DEXPECT=fail
    -P ${GOLDEN_SRC}/run_golden.cmake)
  set_tests_properties(golden_neg_paths_length PROPERTIES LABELS golden TIMEOUT 120
    ENVIRONMENT "TAXIS_GL_BACKEND=")

  # The Fig. 3-f disc with the agent deposit in place of the patch one
  # collapses: it must fail against the disc's references.
  add_test(NAME golden_neg_disc_agent COMMAND ${GOLDEN_RUN}
    -DSCENE=${GOLDEN_SRC}/disc.yaml -DREF=${GOLDEN_SRC}/ref/disc
    -DOUT=${GOLDEN_OUT}/neg_disc_agent -DSET=signal.deposit=agent -DEXPECT=fail
    -P ${GOLDEN_SRC}/run_golden.cmake)
  set_tests_properties(golden_neg_disc_agent PROPERTIES LABELS golden TIMEOUT 120
    ENVIRONMENT "TAXIS_GL_BACKEND=")

  # Hand-built snapshot pairs, then taxis diff: same must pass, the rest fail.
  add_executable(golden_pairs ${GOLDEN_SRC}/golden_pairs.c)
  target_link_libraries(golden_pairs PRIVATE taxis_gfx taxis_image m)
  target_compile_definitions(golden_pairs PRIVATE
    TAXIS_TEST_SHADER_DIR="${CMAKE_CURRENT_LIST_DIR}/../shaders")
  add_test(NAME golden_pairs_render COMMAND ${CMAKE_COMMAND} -E env TAXIS_GL_BACKEND=
    sh -c "mkdir -p '${GOLDEN_OUT}/pairs' && '$<TARGET_FILE:golden_pairs>' '${GOLDEN_OUT}/pairs' 256")
  set_tests_properties(golden_pairs_render PROPERTIES LABELS golden FIXTURES_SETUP golden_pairs)
  foreach(pair "same 0" "patch 1" "moved 1" "cmap 1")
    separate_arguments(pair)
    list(GET pair 0 v)
    list(GET pair 1 expect)
    if(expect EQUAL 0)
      set(tname golden_pos_${v})
    else()
      set(tname golden_neg_${v})
    endif()
    add_test(NAME ${tname} COMMAND ${GOLDEN_RUN} -DA=${GOLDEN_OUT}/pairs/base.png
      -DB=${GOLDEN_OUT}/pairs/${v}.png -DOUT=${GOLDEN_OUT}/pairs/${v}.diff.png -DEXPECT=${expect}
      -P ${GOLDEN_SRC}/expect_diff.cmake)
    set_tests_properties(${tname} PROPERTIES LABELS golden FIXTURES_REQUIRED golden_pairs)
  endforeach()

  # The figure code alone (no GL): plots and montage composition on pixels.
  add_executable(test_figure ${CMAKE_CURRENT_LIST_DIR}/test_figure.c
    ${CMAKE_CURRENT_LIST_DIR}/../src/figure/figure.c ${CMAKE_CURRENT_LIST_DIR}/../src/figure/figdraw.c
    ${CMAKE_CURRENT_LIST_DIR}/../src/figure/canvas.c)
  target_include_directories(test_figure PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
  target_link_libraries(test_figure PRIVATE taxis_gfx taxis_image PkgConfig::CAIRO m)
  add_test(NAME figure COMMAND test_figure)
  set_tests_properties(figure PROPERTIES LABELS render)

  add_custom_target(golden-update
    COMMAND sh ${GOLDEN_SRC}/update.sh ${CMAKE_BINARY_DIR}
    DEPENDS taxis
    COMMENT "Regenerating tests/golden/ref from this build"
    VERBATIM)
endif()
