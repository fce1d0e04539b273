# Frame sources and sinks, image and array files.
add_library(xfeat_platform STATIC
  io/npy.cc
  io/atomic_write.cc
  io/exif_orientation.cc
  io/image_file.cc
  io/image_limits.cc
  io/jpeg_decode.cc
  io/png_decode.cc
  io/png_encode.cc
  io/pnm_decode.cc
  io/regular_file.cc)
target_include_directories(xfeat_platform PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_platform PUBLIC xfeat_image)

# PNG and JPEG through libpng and libjpeg-turbo (Debian libpng-dev, libjpeg62-turbo-dev; both
# fuzzed upstream, and what OpenCV decodes with). A cross build links the target's multiarch
# packages (libpng-dev:arm64 ...: scripts/install-deps.sh --cross-aarch64), which live in
# /usr/lib/<triplet> where the cross compiler looks but CMake's sysroot-rooted search does not.
if(CMAKE_CROSSCOMPILING)
  set(_xfeat_triplet "${CMAKE_LIBRARY_ARCHITECTURE}")
  if(NOT _xfeat_triplet)  # aarch64-linux-gnu, from the compiler itself
    execute_process(COMMAND ${CMAKE_C_COMPILER} -dumpmachine OUTPUT_VARIABLE _xfeat_triplet
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  set(_xfeat_target_libs NO_DEFAULT_PATH NO_CMAKE_FIND_ROOT_PATH PATHS /usr/lib/${_xfeat_triplet})
endif()
find_path(XFEAT_PNG_INCLUDE_DIR png.h PATH_SUFFIXES libpng16)
find_library(XFEAT_PNG_LIBRARY NAMES png16 png ${_xfeat_target_libs})
find_path(XFEAT_JPEG_INCLUDE_DIR jpeglib.h)
find_library(XFEAT_JPEG_LIBRARY NAMES jpeg ${_xfeat_target_libs})
foreach(_lib PNG JPEG)
  if(NOT XFEAT_${_lib}_INCLUDE_DIR OR NOT XFEAT_${_lib}_LIBRARY)
    message(FATAL_ERROR "${_lib} library not found: install libpng-dev and libjpeg62-turbo-dev "
                        "(for a cross build, the target's: scripts/install-deps.sh --cross-aarch64)")
  endif()
endforeach()
target_include_directories(xfeat_platform PRIVATE ${XFEAT_PNG_INCLUDE_DIR} ${XFEAT_JPEG_INCLUDE_DIR})
target_link_libraries(xfeat_platform PRIVATE ${XFEAT_PNG_LIBRARY} ${XFEAT_JPEG_LIBRARY})
add_subdirectory(stream)
add_subdirectory(capture)
add_subdirectory(view)
