cmake_minimum_required(VERSION 3.25)
project(xfeat_edge VERSION 0.1.0 LANGUAGES C CXX)

# XFeat as a fixed C++ graph: codegen (host tool) turns the published weights into a static graph
# for one frame size; runtime/ runs it; platform/ feeds it frames; cli/ is the `xfeat` program.
# include/xfeat/ is the public API (installed; cmake/Install.cmake); every other header is
# private to its library. As a subproject (add_subdirectory) it leaves the parent's build type,
# output folders, warnings and tests alone.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The static libraries also go into shared objects: the Python module, a user's plugin.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(GNUInstallDirs)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

option(XFEAT_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(XFEAT_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(XFEAT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(XFEAT_FRAME_SIZE "480x360" CACHE STRING "Frame size WxH the generated graph is built for")

if(PROJECT_IS_TOP_LEVEL)
  add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
  if(XFEAT_WERROR)
    add_compile_options(-Werror)
  endif()
endif()

# The public API: include/xfeat/*.h, included as "xfeat/NAME.h" (target xfeat::headers).
add_library(xfeat_headers INTERFACE)
target_include_directories(xfeat_headers INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(xfeat_headers INTERFACE cxx_std_17)
include_directories(${PROJECT_SOURCE_DIR}/include)  # and so does every target of this tree
# What generated model code includes besides them: kernel and thread-pool headers, which are
# private to the runtime (installed under include/xfeat/internal for xfeat_generate_model).
add_library(xfeat_model_support INTERFACE)
target_include_directories(xfeat_model_support INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/xfeat/internal>)

include(cmake/SharedData.cmake)   # XFEAT_SHARED: where ../shared (weights, goldens, data) lives
include(cmake/KernelIsa.cmake)    # XFEAT_ISA: the kernels the generated graphs call

# Libraries, bottom-up: codegen only runs on the build host (cross builds take only its
# dependency-free xfeat_codegen_model); runtime/platform run on the device.
add_subdirectory(runtime)
add_subdirectory(platform)
add_subdirectory(codegen)
target_link_libraries(xfeat_model_support INTERFACE xfeat_headers xfeat_kernels xfeat_threads)
include(cmake/GeneratedModel.cmake) # runs xfeat-codegen: target xfeat_model
add_subdirectory(pipeline)         # source -> tracks -> stream, the loop of `xfeat track`
include(cmake/Install.cmake)      # xfeat::* aliases, install rules, package config
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(python)          # the xfeat_edge Python module (host builds with pybind11)

if(XFEAT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installed as well: this build's model (xfeat::model, header include/xfeat/model/xfeat_model.h),
# the programs, and the systemd units of firmware_examples/.
set_target_properties(xfeat_model PROPERTIES EXPORT_NAME model)
add_library(xfeat::model ALIAS xfeat_model)
target_include_directories(xfeat_model PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/xfeat/model>)
xfeat_install_libraries(xfeat_model)
install(FILES ${PROJECT_BINARY_DIR}/generated/xfeat_model.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/xfeat/model)
xfeat_install_package_files(xfeat_pipeline xfeat_capture xfeat_stream xfeat_platform xfeat_star xfeat_model xfeat_runtime
  xfeat_track xfeat_match xfeat_postprocess xfeat_image xfeat_kernels xfeat_threads)
install(TARGETS xfeat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET xfeat-codegen)
  install(TARGETS xfeat-codegen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
include(cmake/Packaging.cmake)    # systemd units, CPack .deb
