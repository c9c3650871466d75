# taxis diff A B with the default tolerance must exit EXPECT (0 pass,
# 1 differ; 2, an error, never counts). cmake -P, with
#   -DTAXIS=bin -DA=png -DB=png -DEXPECT=0|1 [-DOUT=diff.png]
set(extra)
if(OUT)
  set(extra --out ${OUT})
endif()
execute_process(COMMAND ${TAXIS} diff ${A} ${B} ${extra}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL EXPECT)
  message(FATAL_ERROR "taxis diff ${A} ${B} exited ${rc}, expected ${EXPECT}")
endif()
