# Run folders, checkpoints, sweeps and Slurm scripts that no input,
# neighbour or crafted file can turn against the user (label harden; cli
# for the end-to-end cases).
if(TARGET taxis)
  foreach(c slurm paths dotsweep links force7 lock fifo yaml reference resume sweeppaths firstsecond pathkeys sigrace shaders recheck drawhash relpaths)
    add_test(NAME harden_${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/harden_test.sh $<TARGET_FILE:taxis> ${c})
    set_tests_properties(harden_${c} PROPERTIES LABELS "harden;cli" TIMEOUT 300)
  endforeach()
endif()
