# Frame sources and sinks, image and array files.
add_library(xfeat_platform STATIC
  io/npy.cc
  io/atomic_write.cc
  io/exif_orientation.cc
  io/image_file.cc
  io/png_gamma.cc
  io/pnm_decode.cc)
target_include_directories(xfeat_platform PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_platform PUBLIC xfeat_image)

# PNG/JPEG decoding and PNG writing: stb_image(+_write), which Debian ships compiled as libstb
# (package libstb-dev), as target xfeat_stb. find_path/find_library rather than pkg-config so a
# cross sysroot works too. A cross build without the target's libstb (the usual case: Debian has
# no libstb for the cross sysroot) compiles stb's implementation itself from the build host's
# headers, which are the complete, architecture-independent source.
find_path(XFEAT_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb)
find_library(XFEAT_STB_LIBRARY stb)
if(NOT XFEAT_STB_INCLUDE_DIR OR (NOT XFEAT_STB_LIBRARY AND NOT CMAKE_CROSSCOMPILING))
  message(FATAL_ERROR "stb_image not found: install libstb-dev (headers in include/stb, libstb.so)")
endif()
if(XFEAT_STB_LIBRARY)
  add_library(xfeat_stb INTERFACE)
  target_include_directories(xfeat_stb INTERFACE ${XFEAT_STB_INCLUDE_DIR})
  target_link_libraries(xfeat_stb INTERFACE ${XFEAT_STB_LIBRARY})
else()
  message(STATUS "xfeat_platform: no target libstb, compiling stb_image(_write) from ${XFEAT_STB_INCLUDE_DIR}")
  add_library(xfeat_stb STATIC io/stb_implementation.c)
  target_include_directories(xfeat_stb PUBLIC ${XFEAT_STB_INCLUDE_DIR})
  target_link_libraries(xfeat_stb PRIVATE m)
  set_source_files_properties(io/stb_implementation.c PROPERTIES COMPILE_OPTIONS "-w")  # third-party code
endif()
target_link_libraries(xfeat_platform PRIVATE xfeat_stb)
add_subdirectory(stream)
add_subdirectory(capture)
add_subdirectory(view)
