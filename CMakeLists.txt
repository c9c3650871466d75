cmake_minimum_required(VERSION 3.18)
project(taxis VERSION 0.1.0 LANGUAGES C)

# taxis: agent-particle taxis aggregation (Dembele & Cambier 2012), simulated
# and rendered headless. The core builds without GL or libav.

option(TAXIS_CORE_ONLY "Build only the simulation core and its unit tests (no GL, no libav)" OFF)
set(TAXIS_MPI AUTO CACHE STRING "taxis sweep over MPI ranks: AUTO (when OpenMPI is found), ON or OFF")
option(TAXIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TAXIS_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; ASan+UBSan on everything)" OFF)
option(TAXIS_FUZZ_COVERAGE "With TAXIS_FUZZ: clang's source coverage too, for tools/fuzz.sh coverage" OFF)
option(BUILD_TESTING "Build the tests and benchmarks" ON)

include(GNUInstallDirs)
# libtaxis.so.1: the ABI number, raised when a public function changes
# (1: the scene opaque, set and read by key); the library's file is
# libtaxis.so.ABI.REVISION.FIX
set(TAXIS_SOVERSION 1)
set(TAXIS_LIB_VERSION 1.0.0)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
# -O3 vectorises elementwise loops; with -ffp-contract=off and no fast-math
# no floating-point operation is reordered, so results stay bit-exact
# (-fno-math-errno and -fno-trapping-math only let branch-free loops with
# sqrt and division vectorise: the values are the same IEEE results).
set(CMAKE_C_FLAGS_RELEASE "-O3")
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno -fno-trapping-math)
# C accepts these with a warning and builds wrong code (a pointer's
# pointer passed on, an int taken for a pointer): they are errors here.
add_compile_options(-Werror=implicit-function-declaration -Werror=incompatible-pointer-types -Werror=int-conversion)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
# Every object goes into libtaxis.so as well as into the command: position
# independent, and calls inside the library bound directly (no interposition
# of its own functions), so the library's code is the command's code.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
# Only the functions marked TAXIS_API (include/taxis/status.h) are seen
# outside libtaxis.so; every other symbol of its objects stays inside.
set(CMAKE_C_VISIBILITY_PRESET hidden)

if(TAXIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(TAXIS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TAXIS_FUZZ needs clang (libFuzzer): CC=clang cmake -DTAXIS_FUZZ=ON ...")
  endif()
  # every object gets the fuzzer's coverage hooks; only the harnesses link its main
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
  if(TAXIS_FUZZ_COVERAGE)
    # which lines a corpus reaches (tools/fuzz.sh coverage); the sanitizers
    # stay, so the code measured is the code fuzzed
    add_compile_options(-fprofile-instr-generate -fcoverage-mapping)
    add_link_options(-fprofile-instr-generate)
  endif()
endif()

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)

find_package(ZLIB REQUIRED)

# --- core: the model, the scene, io --------------------------------------
# Three parts, one a folder, each linking only the one below it (the
# folders' order is CONVENTIONS.md's; tests/layers_check.sh checks it).
set(TAXIS_MODEL_SOURCES
  src/model/params.c src/model/kernel.c src/model/neighbours.c src/model/neighbours_zone.c
  src/model/neighbours_avx2.c src/model/neighbours_avx512.c src/model/isa.c src/model/signal.c
  src/model/sim.c src/model/sim_access.c src/model/density.c src/model/chemotaxis.c src/model/detect.c
  src/model/detect_learn.c src/model/detect_structures.c src/model/detect_track.c src/model/groups.c
  src/model/behaviour.c src/model/trails.c src/model/snapshot.c src/model/share.c src/model/status.c src/model/team.c)
set(TAXIS_SCENE_SOURCES
  src/scene/scene.c src/scene/scene_keys.c src/scene/scene_apply.c src/scene/scene_check.c
  src/scene/scene_validate.c src/scene/scene_yaml.c src/scene/scene_write.c src/scene/yaml_util.c
  src/scene/scene_api.c src/scene/positions.c src/scene/scene_types.c)
set(TAXIS_IO_SOURCES
  src/io/file.c src/io/sim_create.c src/io/output.c src/io/checkpoint.c src/io/vtk.c src/io/runfiles.c)
set(TAXIS_CORE_SOURCES ${TAXIS_MODEL_SOURCES} ${TAXIS_SCENE_SOURCES} ${TAXIS_IO_SOURCES})
# The build id a checkpoint records: the model's sources and headers, the
# compiler and its flags (cmake/build_id.cmake).
file(GLOB TAXIS_CORE_HEADERS ${CMAKE_CURRENT_SOURCE_DIR}/include/taxis/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/*.h ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.h)
set(TAXIS_ID_FILES ${TAXIS_CORE_SOURCES} ${TAXIS_CORE_HEADERS})
list(TRANSFORM TAXIS_ID_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ REGEX "^src/")
string(REPLACE ";" "|" TAXIS_ID_FILE_LIST "${TAXIS_ID_FILES}")
string(TOUPPER "${CMAKE_BUILD_TYPE}" TAXIS_BT)
get_directory_property(TAXIS_OPTS COMPILE_OPTIONS)
string(REPLACE ";" " " TAXIS_OPTS "${TAXIS_OPTS}")
set(TAXIS_ID_SALT "${TAXIS_OPTS} ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${TAXIS_BT}} sanitize=${TAXIS_SANITIZE} ${CMAKE_SYSTEM_PROCESSOR}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_build_id.h
  COMMAND ${CMAKE_COMMAND} "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_build_id.h"
          "-DFILES=${TAXIS_ID_FILE_LIST}" "-DSALT=${TAXIS_ID_SALT}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_id.cmake
  VERBATIM
  DEPENDS ${TAXIS_ID_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_id.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_if_changed.cmake
  COMMENT "build id of the model")
# Each part is compiled once, as an object library (NAME_obj); the static
# library NAME holds its objects for the command and the tests, and
# libtaxis (below) is made of the same objects.
function(taxis_part name)
  add_library(${name}_obj OBJECT ${ARGN})
  target_include_directories(${name}_obj PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  add_library(${name} STATIC)
  target_link_libraries(${name} PUBLIC ${name}_obj)
  # the static parts are the library's insides: who links them (the
  # command, the tests, the benches) reads its private headers too
  target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  set_property(GLOBAL APPEND PROPERTY TAXIS_PARTS ${name}_obj)
endfunction()

# safe opens of a run folder's files, for the core, the image and the
# video parts alike (src/model/safefile.h)
taxis_part(taxis_safefile src/model/safefile.c)
taxis_part(taxis_model ${TAXIS_MODEL_SOURCES})
target_link_libraries(taxis_model_obj PUBLIC OpenMP::OpenMP_C m)
target_link_libraries(taxis_model PUBLIC taxis_safefile)
taxis_part(taxis_scene ${TAXIS_SCENE_SOURCES})
target_link_libraries(taxis_scene_obj PUBLIC PkgConfig::YAML OpenMP::OpenMP_C m)
target_link_libraries(taxis_scene PUBLIC taxis_model)
taxis_part(taxis_io ${TAXIS_IO_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_build_id.h)
target_include_directories(taxis_io_obj PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(taxis_io_obj PUBLIC PkgConfig::YAML OpenMP::OpenMP_C ZLIB::ZLIB m)
target_link_libraries(taxis_io PUBLIC taxis_scene)
# the three together: what the command, the tests and the benches link
add_library(taxis_core INTERFACE)
target_link_libraries(taxis_core INTERFACE taxis_io)
set(TAXIS_PC_REQUIRES "yaml-0.1 zlib")

enable_testing()

if(NOT TAXIS_CORE_ONLY)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
  pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
  pkg_check_modules(AV REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)
  # cairo draws the command's figures as PDF and SVG (src/figure/figdraw.c).
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-ft cairo-pdf cairo-png)

  # --- image: PNG I/O and comparison (libpng only) -----------------------
  taxis_part(taxis_image src/media/image.c)
  target_link_libraries(taxis_image_obj PUBLIC PkgConfig::PNG m)
  target_link_libraries(taxis_image PUBLIC taxis_safefile)

  # --- gfx: GL context (OSMesa, EGL), renderer, text ---------------------
  # The shaders are compiled into the library (cmake/embed_shaders.cmake):
  # a moved or installed taxis draws without this folder.
  file(GLOB TAXIS_SHADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.vert
    ${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.frag)
  list(SORT TAXIS_SHADERS)
  set(TAXIS_SHADERS_C ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders.c)
  add_custom_command(OUTPUT ${TAXIS_SHADERS_C}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${CMAKE_COMMAND} "-DOUT=${TAXIS_SHADERS_C}" "-DSHADERS=${TAXIS_SHADERS}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${TAXIS_SHADERS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/write_if_changed.cmake
    COMMENT "Embedding the shaders" VERBATIM)

  taxis_part(taxis_gfx src/render/glctx.c src/render/render.c src/render/render_program.c
    src/render/render_frame.c src/render/render_overlay.c src/render/render_heatmap.c
    src/render/render_occlusion.c src/render/render_links.c src/render/render_particles.c src/render/render_structures.c
    src/render/render_paths.c
    src/render/render_compose.c src/render/render_snapshot.c src/render/compose_x86.c
    src/render/linkraster.c src/render/text.c src/render/colormap.c src/render/ticks.c
    src/render/linkraster_x86.c ${TAXIS_SHADERS_C})
  target_compile_definitions(taxis_gfx_obj PRIVATE GL_GLEXT_PROTOTYPES)
  # Link only OSMesa for GL: it exports the gl* entry points (Debian 12: libOSMesa carries the GL dispatch itself).
  target_link_libraries(taxis_gfx_obj PUBLIC taxis_model_obj taxis_scene_obj taxis_io_obj PkgConfig::OSMESA PkgConfig::FREETYPE m)
  target_link_libraries(taxis_gfx PUBLIC taxis_core)
  string(APPEND TAXIS_PC_REQUIRES " osmesa freetype2 libpng libavcodec libavformat libswscale libavutil")
  if(EGL_FOUND)
    target_compile_definitions(taxis_gfx_obj PRIVATE TAXIS_HAVE_EGL=1)
    target_link_libraries(taxis_gfx_obj PUBLIC PkgConfig::EGL)
    string(APPEND TAXIS_PC_REQUIRES " egl")
  endif()

  # --- video: in-process H.264 ------------------------------------------
  taxis_part(taxis_video src/media/video.c)
  target_link_libraries(taxis_video_obj PUBLIC PkgConfig::AV)
  target_link_libraries(taxis_video PUBLIC taxis_safefile)

  # --- the taxis command -------------------------------------------------
  add_executable(taxis src/cli/main.c src/run/run.c src/run/framequeue.c src/run/renderstage.c
    src/run/rundir.c src/figure/figure.c src/figure/canvas.c src/run/progress.c
    src/render/render_snapshot.c
    src/sweep/sweep.c src/sweep/coreslots.c src/sweep/sweepfile.c src/sweep/sweeptable.c src/sweep/sweepplot.c
    src/sweep/sweep_mpi.c src/figure/sweepfig.c
    src/cli/help.c src/cli/options.c src/cli/version.c src/run/reference.c src/run/joinshares.c
    src/run/drawcheck.c)
  target_include_directories(taxis PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
  # the renderer, the movie writer and MPI are modules opened on first use
  # (cmake/modules.cmake)
  include(cmake/modules.cmake)
  target_compile_definitions(taxis PRIVATE TAXIS_VERSION="${PROJECT_VERSION}")

  # The git commit for --version, looked up at every build.
  add_custom_target(taxis_git
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
    COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_git.h -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/gitversion.cmake
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/taxis_git.h VERBATIM)
  add_dependencies(taxis taxis_git)

  # The man page, from the same help table as `taxis COMMAND --help`.
  add_executable(taxis_manpage src/cli/manpage.c src/cli/help.c)
  target_include_directories(taxis_manpage PRIVATE src include)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/taxis.1
    COMMAND taxis_manpage ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/taxis.1
    DEPENDS taxis_manpage COMMENT "Writing the man page taxis.1" VERBATIM)
  add_custom_target(taxis_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/taxis.1)

  if(BUILD_TESTING)
    add_executable(taxis_bench bench/bench.c)
    target_link_libraries(taxis_bench PRIVATE taxis_core taxis_gfx taxis_image taxis_video)
    target_include_directories(taxis_bench PRIVATE src)
  endif()
elseif(BUILD_TESTING)
  add_executable(taxis_bench bench/bench.c)
  target_link_libraries(taxis_bench PRIVATE taxis_core)
  target_include_directories(taxis_bench PRIVATE src)
  target_compile_definitions(taxis_bench PRIVATE TAXIS_CORE_ONLY=1)
endif()

# libtaxis (shared and static), headers, pkg-config and CMake package, man
# page, completion, the .deb (cmake/install.cmake).
include(cmake/install.cmake)

# Tests: one .cmake file per area, each registering small C programs with
# CTest and a label (unit, render, video, golden, cli, docs, install).
if(BUILD_TESTING)
  file(GLOB TAXIS_TEST_CMAKE ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cmake)
  list(SORT TAXIS_TEST_CMAKE)
  foreach(f ${TAXIS_TEST_CMAKE})
    include(${f})
  endforeach()
endif()
# Sanitized code runs several times slower (-O0, shadow memory): every
# test's own time limit is stretched five-fold there.
if(TAXIS_SANITIZE)
  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(t ${_tests})
    get_test_property(${t} TIMEOUT _to)
    if(_to)
      math(EXPR _to "${_to} * 5")
      set_tests_properties(${t} PROPERTIES TIMEOUT ${_to})
    endif()
  endforeach()
  # OpenMPI dlclose's its components before exit: LeakSanitizer reports their
  # allocations from unnamed modules no suppression can match.
  foreach(t sweep_mpi sweep_slurm)
    if(TEST ${t})
      set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endforeach()
endif()
