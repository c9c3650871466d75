# A program of your own against an installed taxis:
#   cmake -S examples -B build-embed -DCMAKE_PREFIX_PATH=/where/taxis/is/installed
#   cmake --build build-embed && build-embed/embed scenes/default.yaml
#   build-embed/behaviour scenes/default.yaml     (a velocity hook of its own)
cmake_minimum_required(VERSION 3.18)
project(taxis_embed LANGUAGES C)
find_package(taxis 0.1 REQUIRED)
add_executable(embed embed.c)
target_link_libraries(embed PRIVATE taxis::taxis)
add_executable(behaviour behaviour.c)
target_link_libraries(behaviour PRIVATE taxis::taxis m)
