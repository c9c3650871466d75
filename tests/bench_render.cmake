# bench_render [FRAMES [OUTDIR]]: per-frame simulate / draw / PNG / convert /
# encode at 1920x1080 and `taxis run` end to end (bench/bench_render.c).
# A benchmark, not a test: not registered with CTest.
if(TARGET taxis_gfx)
  add_executable(bench_render ${CMAKE_CURRENT_LIST_DIR}/../bench/bench_render.c)
  target_link_libraries(bench_render PRIVATE taxis_core taxis_gfx taxis_image taxis_video)
  if(TARGET taxis)
    target_compile_definitions(bench_render PRIVATE TAXIS_BIN="$<TARGET_FILE:taxis>")
  endif()
endif()

# bench_checkpoint big [N] | paper [REPS]: checkpoints and VTK dumps at 10^6
# agents, and checkpoints' cost in the paper's run (bench/bench_checkpoint.c).
# A benchmark, not a test: not registered with CTest.
add_executable(bench_checkpoint ${CMAKE_CURRENT_LIST_DIR}/../bench/bench_checkpoint.c)
target_link_libraries(bench_checkpoint PRIVATE taxis_core)
target_include_directories(bench_checkpoint PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
