# video: encoder tests (label "video") and the 1080p encode benchmark.
if(TARGET taxis_video)
  set(_vdir ${CMAKE_CURRENT_LIST_DIR})
  set(_vout ${CMAKE_CURRENT_BINARY_DIR}/video-test)
  file(MAKE_DIRECTORY ${_vout})

  # The test reads movies back with libavformat/libavcodec directly.
  add_executable(test_video ${_vdir}/test_video.c)
  target_link_libraries(test_video PRIVATE taxis_video)
  add_executable(video_kill_writer ${_vdir}/video_kill_writer.c)
  target_link_libraries(video_kill_writer PRIVATE taxis_video)

  add_executable(test_video_resume ${_vdir}/test_video_resume.c)
  target_link_libraries(test_video_resume PRIVATE taxis_video)
  add_test(NAME video_resume COMMAND test_video_resume ${_vout})
  set_tests_properties(video_resume PROPERTIES LABELS video TIMEOUT 120)
  add_test(NAME video_encode_decode COMMAND test_video encode ${_vout})
  add_test(NAME video_kill COMMAND test_video kill ${_vout} $<TARGET_FILE:video_kill_writer>)
  add_test(NAME video_fallback COMMAND test_video fallback ${_vout})
  add_test(NAME video_errors COMMAND test_video errors ${_vout})
  set_tests_properties(video_encode_decode video_kill video_fallback video_errors
    PROPERTIES LABELS video TIMEOUT 120)

  # bench_video [frames] [outdir]: median ms a frame at 1920x1080 for the
  # colour conversion and the encode, for x264 ultrafast, veryfast, medium.
  add_executable(bench_video ${_vdir}/../bench/bench_video.c)
  target_link_libraries(bench_video PRIVATE taxis_video)
endif()
