cmake_minimum_required(VERSION 3.25)
project(xfeat_edge VERSION 0.1.0 LANGUAGES C CXX)

# XFeat as a fixed C++ graph: codegen (host tool) turns the published weights into a static graph
# for one frame size; runtime/ runs it; platform/ feeds it frames; cli/ is the `xfeat` program.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(XFEAT_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(XFEAT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(XFEAT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(XFEAT_FRAME_SIZE "480x360" CACHE STRING "Frame size WxH the generated graph is built for")
set(XFEAT_TOP_K "4096" CACHE STRING "Keypoint capacity fixed at build time")

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(XFEAT_WERROR)
  add_compile_options(-Werror)
endif()

include(cmake/SharedData.cmake)   # XFEAT_SHARED: where ../shared (weights, goldens, data) lives
include(cmake/KernelIsa.cmake)    # XFEAT_ISA: the kernels the generated graphs call

# Libraries, bottom-up: codegen only runs on the build host (cross builds take only its
# dependency-free xfeat_codegen_model); runtime/platform run on the device.
add_subdirectory(runtime)
add_subdirectory(platform)
add_subdirectory(codegen)
include(cmake/GeneratedModel.cmake) # runs xfeat-codegen: target xfeat_model
add_subdirectory(pipeline)         # source -> tracks -> stream, the loop of `xfeat track`
add_subdirectory(cli)
add_subdirectory(bench)

if(XFEAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
