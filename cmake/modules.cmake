# modules.cmake: the command's modules (src/run/modules.h). The renderer,
# the text and the movie writer (the taxis_gfx and taxis_video parts, with
# a copy of the core they call) are taxis-media.so; the sweep over MPI
# ranks is taxis-mpi.so. The command links neither: it opens each on first
# use, from beside itself (the build tree) or from LIBDIR/taxis (installed),
# so that the commands that draw nothing never load GL, libav or OpenMPI.
# Each module exports one function, the getter of its table of functions
# (src/run/lazy_media.h, src/sweep/sweep_mpi.c), and binds its own symbols
# (-Bsymbolic): the command's forwarding functions of the same names are
# never called from inside it.
find_package(Threads REQUIRED)
file(RELATIVE_PATH TAXIS_MODULE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/taxis)

function(taxis_module_exports target getter)
  set(map ${CMAKE_CURRENT_BINARY_DIR}/generated/${target}.map)
  file(CONFIGURE OUTPUT ${map} CONTENT "{\n  global: ${getter};\n  local: *;\n};\n")
  target_link_options(${target} PRIVATE LINKER:-Bsymbolic LINKER:--no-undefined LINKER:--version-script=${map})
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${map})
  set_target_properties(${target} PROPERTIES PREFIX "")
endfunction()

# figdraw (cairo: figures as PDF and SVG) and the canvas it draws PNGs on
# are in it too, so cairo is loaded only by a figure.
add_library(taxis_media MODULE src/run/version_media.c src/figure/figdraw.c src/figure/canvas.c)
target_link_libraries(taxis_media PRIVATE taxis_gfx_obj taxis_video_obj taxis_model_obj taxis_scene_obj taxis_io_obj taxis_safefile_obj taxis_image_obj PkgConfig::PNG PkgConfig::CAIRO)
target_include_directories(taxis_media PRIVATE src)
set_target_properties(taxis_media PROPERTIES OUTPUT_NAME taxis-media)
taxis_module_exports(taxis_media taxis_media_fns)

target_sources(taxis PRIVATE src/run/modules.c src/run/lazy_media.c)
target_link_libraries(taxis PRIVATE taxis_core taxis_image ${CMAKE_DL_LIBS} Threads::Threads)
set_source_files_properties(src/run/modules.c PROPERTIES
  COMPILE_DEFINITIONS "TAXIS_MODULE_DIR=\"${TAXIS_MODULE_DIR}\"")
add_dependencies(taxis taxis_media)
set(TAXIS_MODULES taxis_media)

# MPI (OpenMPI): `taxis sweep` under mpirun shares its runs among the
# ranks (src/sweep/sweep_mpi.c); without it the sweep runs on one machine.
if(NOT TAXIS_MPI STREQUAL "OFF")
  if(TAXIS_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    add_library(taxis_mpi MODULE src/sweep/sweep_mpi.c)
    target_link_libraries(taxis_mpi PRIVATE MPI::MPI_C)
    target_compile_definitions(taxis_mpi PRIVATE TAXIS_HAVE_MPI=1)
    set_target_properties(taxis_mpi PROPERTIES OUTPUT_NAME taxis-mpi)
    taxis_module_exports(taxis_mpi taxis_mpi_fns)
    target_compile_definitions(taxis PRIVATE TAXIS_MPI_MODULE=1)
    add_dependencies(taxis taxis_mpi)
    list(APPEND TAXIS_MODULES taxis_mpi)
  endif()
endif()
install(TARGETS ${TAXIS_MODULES} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/taxis)
