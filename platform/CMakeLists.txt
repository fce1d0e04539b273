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
# (package libstb-dev). find_path/find_library rather than pkg-config so a cross sysroot works too.
find_path(XFEAT_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb)
find_library(XFEAT_STB_LIBRARY stb)
if(NOT XFEAT_STB_INCLUDE_DIR OR NOT XFEAT_STB_LIBRARY)
  message(FATAL_ERROR "stb_image not found: install libstb-dev (headers in include/stb, libstb.so)")
endif()
target_include_directories(xfeat_platform PRIVATE ${XFEAT_STB_INCLUDE_DIR})
target_link_libraries(xfeat_platform PRIVATE ${XFEAT_STB_LIBRARY})
add_subdirectory(stream)
add_subdirectory(capture)
