# One golden run (cmake -P): taxis run SCENE --reference REF into OUT, and
# with FIGURE=1 also figure.png against REF/figure.png. EXPECT=fail inverts
# it: the run must report failed frames (a negative case). The actual frames
# and the diff images (OUT/frames/NNNNNN.diff.png, OUT/figure.diff.png) stay
# in OUT, in the build directory, for inspection.
#   -DTAXIS=bin -DSCENE=yaml -DREF=dir -DOUT=dir [-DTHREADS=n] [-DFIGURE=1]
#   [-DSET=key=value] [-DEXPECT=pass|fail]
if(NOT THREADS)
  set(THREADS 1)
endif()
if(NOT EXPECT)
  set(EXPECT pass)
endif()
file(REMOVE_RECURSE ${OUT})
set(extra)
if(SET)
  set(extra --set ${SET})
endif()
execute_process(
  COMMAND ${TAXIS} run ${SCENE} --out ${OUT} --threads ${THREADS} --quiet --reference ${REF} ${extra}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(EXPECT STREQUAL "fail")
  if(rc EQUAL 1 AND err MATCHES "frames compared, [1-9][0-9]* failed")
    message("expected failure seen: the changed run does not match the references")
    return()
  endif()
  message(FATAL_ERROR "the changed run was expected to fail the comparison (exit 1 with failed frames), got exit ${rc}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "taxis run exited ${rc}: frames differ from ${REF}; actual frames and "
                      "NNNNNN.diff.png are in ${OUT}/frames")
endif()
if(FIGURE)
  execute_process(
    COMMAND ${TAXIS} diff ${OUT}/figure.png ${REF}/figure.png --out ${OUT}/figure.diff.png
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("figure.png vs reference:\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "figure.png differs from ${REF}/figure.png (exit ${rc}); see ${OUT}/figure.png "
                        "and ${OUT}/figure.diff.png")
  endif()
endif()
