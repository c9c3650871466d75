# write_if_changed.cmake: taxis_write_if_changed(OUT TEXT) writes TEXT to
# OUT only when OUT does not already hold it -- so that a generated file
# keeps its time stamp and nothing that includes it is rebuilt for nothing
# -- and atomically (a temporary name, then a rename), so that a build
# stopped half-way never leaves a half-written file under the final name.
# For the cmake -P scripts of this folder.
function(taxis_write_if_changed out text)
  if(EXISTS "${out}")
    file(READ "${out}" old)
    if(old STREQUAL text)
      return()
    endif()
  endif()
  file(WRITE "${out}.tmp" "${text}")
  file(RENAME "${out}.tmp" "${out}")
endfunction()
