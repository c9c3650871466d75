# Renderer and image tests. `unit`: PNG I/O and comparison (no GL);
# `render`: GL drawing checked on pixels (OSMesa; EGL skips with 77 when no
# EGL display is available). render_demo writes the README example frame.
if(TARGET taxis_image)
  add_executable(test_image ${CMAKE_CURRENT_LIST_DIR}/test_image.c)
  target_link_libraries(test_image PRIVATE taxis_image)
  target_compile_definitions(test_image PRIVATE TAXIS_TEST_FUZZ_DIR="${CMAKE_CURRENT_LIST_DIR}/fuzz")
  add_test(NAME image COMMAND test_image)
  set_tests_properties(image PROPERTIES LABELS unit)
endif()

if(TARGET taxis_gfx)
  # the CPU link raster alone (no GL context)
  add_executable(test_linkraster ${CMAKE_CURRENT_LIST_DIR}/test_linkraster.c)
  target_include_directories(test_linkraster PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src)
  target_link_libraries(test_linkraster PRIVATE taxis_gfx)
  add_test(NAME linkraster COMMAND test_linkraster)
  set_tests_properties(linkraster PROPERTIES LABELS unit)
  # the same checks on the discs' plain path (the AVX2 window path is the
  # default where the CPU has AVX2), and on the AVX2 path where AVX-512
  # would take the 16-pixel windows
  add_test(NAME linkraster_plain COMMAND test_linkraster)
  set_tests_properties(linkraster_plain PROPERTIES LABELS unit ENVIRONMENT "TAXIS_ISA=plain")
  add_test(NAME linkraster_avx2 COMMAND test_linkraster)
  set_tests_properties(linkraster_avx2 PROPERTIES LABELS unit ENVIRONMENT "TAXIS_ISA=avx2")
endif()

if(TARGET taxis_gfx AND TARGET taxis_image)
  add_executable(test_render ${CMAKE_CURRENT_LIST_DIR}/test_render.c)
  target_link_libraries(test_render PRIVATE taxis_gfx taxis_image)
  target_compile_definitions(test_render PRIVATE
    TAXIS_TEST_SHADER_DIR="${CMAKE_CURRENT_LIST_DIR}/../shaders")
  add_test(NAME render COMMAND test_render)
  set_tests_properties(render PROPERTIES LABELS render ENVIRONMENT "TAXIS_GL_BACKEND=")
  # the same on the plain (non-AVX2) raster and composite paths
  add_test(NAME render_plain COMMAND test_render)
  set_tests_properties(render_plain PROPERTIES LABELS render
    ENVIRONMENT "TAXIS_GL_BACKEND=;TAXIS_ISA=plain")

  add_executable(test_render_egl ${CMAKE_CURRENT_LIST_DIR}/test_render_egl.c)
  target_link_libraries(test_render_egl PRIVATE taxis_gfx taxis_image)
  add_test(NAME render_egl COMMAND test_render_egl)
  set(_egl_env "TAXIS_GL_BACKEND=;EGL_PLATFORM=surfaceless")
  if(TAXIS_SANITIZE)
    # Mesa's EGL driver is dlclose'd before exit: LeakSanitizer then reports
    # its process-lifetime allocations from an "<unknown module>" that no
    # suppression (tools/lsan.supp) can name. ASan's other checks stay on.
    set(_egl_env "${_egl_env};ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(render_egl PROPERTIES LABELS render SKIP_RETURN_CODE 77
    ENVIRONMENT "${_egl_env}")

  # Not a test: regenerates the example frame (render_demo OUT.png [W H]).
  add_executable(render_demo ${CMAKE_CURRENT_LIST_DIR}/render_demo.c)
  target_link_libraries(render_demo PRIVATE taxis_gfx taxis_image)
endif()

# A run through the public headers against libtaxis.so (test_api.c): the
# frame taxis_render_sim draws is the one `taxis run` wrote; a checkpoint
# saved and loaded steps on to the same bits.
if(TARGET taxis)
  add_executable(test_api ${CMAKE_CURRENT_LIST_DIR}/test_api.c)
  target_link_libraries(test_api PRIVATE taxis::taxis PkgConfig::PNG)
  target_include_directories(test_api PRIVATE ${CMAKE_CURRENT_LIST_DIR})
  add_test(NAME api COMMAND sh -c "rm -rf api-run && \"$1\" run \"$2\" --out api-run --quiet \
--set agents.count=400 --set time.steps=20 --set render.every=10 --set render.width=96 \
--set render.height=96 --set figure.steps= --set detection.enabled=true --set video.enabled=false \
--set render.layers=signal,density,links,particles && \"$3\" api-run 20"
    sh $<TARGET_FILE:taxis> ${CMAKE_SOURCE_DIR}/scenes/default.yaml $<TARGET_FILE:test_api>)
  set_tests_properties(api PROPERTIES LABELS render ENVIRONMENT "TAXIS_GL_BACKEND=" TIMEOUT 300)
endif()

# A snapshot cut to a window of the domain (render.view): the renderer's.
if(TARGET taxis_gfx)
  add_executable(test_view tests/test_view.c)
  target_link_libraries(test_view PRIVATE taxis_core taxis_gfx)
  add_test(NAME view COMMAND test_view)
  set_tests_properties(view PROPERTIES LABELS unit)
endif()
