# libjpeg-turbo as target xfeat_jpeg (Debian libjpeg62-turbo-dev). Cross builds take the target's
# multiarch package (libjpeg62-turbo-dev:arm64, scripts/install-deps.sh --cross-aarch64), which
# lives outside the cross sysroot: its library in /usr/lib/<triple>, jconfig.h in
# /usr/include/<triple>, and the architecture-independent headers in /usr/include, which a cross
# build must not put on its include path (the host's libc headers are there): those few headers
# are copied into the build tree instead.
if(TARGET xfeat_jpeg)
  return()
endif()
if(NOT CMAKE_CROSSCOMPILING)
  find_package(JPEG REQUIRED)
  add_library(xfeat_jpeg INTERFACE)
  target_link_libraries(xfeat_jpeg INTERFACE JPEG::JPEG)
  return()
endif()
set(_triple "${CMAKE_LIBRARY_ARCHITECTURE}")
if(NOT _triple)
  set(_triple "${CMAKE_SYSTEM_PROCESSOR}-linux-gnu")
endif()
# The static library: the board's binary then needs no libjpeg of its own, and the emulated tests
# need no loader path into /usr/lib/<triple>.
find_library(XFEAT_JPEG_LIBRARY NAMES libjpeg.a jpeg PATHS /usr/lib/${_triple} NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
find_file(XFEAT_JPEG_CONFIG jconfig.h PATHS /usr/include/${_triple} NO_CMAKE_FIND_ROOT_PATH NO_DEFAULT_PATH)
if(NOT XFEAT_JPEG_LIBRARY OR NOT XFEAT_JPEG_CONFIG OR NOT EXISTS /usr/include/jpeglib.h)
  message(FATAL_ERROR "libjpeg-turbo for ${_triple} not found: scripts/install-deps.sh --cross-aarch64 "
                      "(libjpeg62-turbo-dev:arm64)")
endif()
set(_jpeg_include "${CMAKE_BINARY_DIR}/jpeg-include")
foreach(_h jpeglib.h jmorecfg.h jerror.h)
  configure_file(/usr/include/${_h} ${_jpeg_include}/${_h} COPYONLY)
endforeach()
configure_file(${XFEAT_JPEG_CONFIG} ${_jpeg_include}/jconfig.h COPYONLY)
add_library(xfeat_jpeg INTERFACE)
target_include_directories(xfeat_jpeg SYSTEM INTERFACE ${_jpeg_include})
target_link_libraries(xfeat_jpeg INTERFACE ${XFEAT_JPEG_LIBRARY})
