cmake_minimum_required(VERSION 3.18)
project(mlt VERSION 0.4.2 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MLT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MLT_BUILD_BENCH "Build the benchmarks" ON)
option(MLT_WERROR "Treat warnings in the library and the apps as errors (CI sets it)" OFF)

include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra)
# Front ends (the apps' command lines, the tests) spend no render time in their own
# code: in an optimised build they compile at -O1, which halves their build time. The
# library keeps the build type's flags.
set(MLT_FRONT_END_OPT
  $<$<OR:$<CONFIG:Release>,$<CONFIG:RelWithDebInfo>,$<CONFIG:MinSizeRel>>:-O1>)

add_subdirectory(libmlt)
add_subdirectory(apps)
if(MLT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(MLT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
