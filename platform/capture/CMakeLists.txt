# Frame sources: image directories, raw pipes, V4L2 cameras (kernel UAPI only) and, where the
# system has it, libcamera; plus the capture thread and `xfeat devices` listing.
add_library(xfeat_capture STATIC
  pixel_format.cc
  luma_extract.cc
  frame_fit.cc
  frame_converter.cc
  frame_source_uri.cc
  open_frame_source.cc
  image_directory_source.cc
  raw_stream_source.cc
  linux_v4l2_device.cc
  v4l2_query.cc
  v4l2_format_choice.cc
  v4l2_source.cc
  v4l2_device_list.cc
  capture_thread.cc
  wait_interrupt.cc)
target_include_directories(xfeat_capture PRIVATE ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(xfeat_capture PUBLIC xfeat_platform xfeat_image Threads::Threads)

# libcamera: AUTO builds it in when pkg-config finds libcamera, ON insists, OFF leaves it out.
# Without it `libcamera:` sources fail with "built without libcamera support". A cross build's
# pkg-config would report the build host's libcamera, so there AUTO means OFF: use ON with
# PKG_CONFIG_LIBDIR pointing at the target's .pc files.
set(XFEAT_LIBCAMERA "AUTO" CACHE STRING "libcamera frame source: AUTO, ON or OFF")
set_property(CACHE XFEAT_LIBCAMERA PROPERTY STRINGS AUTO ON OFF)
set(_xfeat_with_libcamera OFF)
if(XFEAT_LIBCAMERA STREQUAL "ON" OR (XFEAT_LIBCAMERA STREQUAL "AUTO" AND NOT CMAKE_CROSSCOMPILING))
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET libcamera)
  endif()
  if(LIBCAMERA_FOUND)
    set(_xfeat_with_libcamera ON)
  elseif(XFEAT_LIBCAMERA STREQUAL "ON")
    message(FATAL_ERROR "XFEAT_LIBCAMERA=ON but pkg-config cannot find libcamera (apt install libcamera-dev)")
  endif()
endif()
if(_xfeat_with_libcamera)
  message(STATUS "xfeat_capture: libcamera ${LIBCAMERA_VERSION} source enabled")
  target_sources(xfeat_capture PRIVATE libcamera_source.cc libcamera_manager.cc)
  target_link_libraries(xfeat_capture PRIVATE PkgConfig::LIBCAMERA)
else()
  message(STATUS "xfeat_capture: libcamera source not built")
  target_sources(xfeat_capture PRIVATE libcamera_source_unavailable.cc)
endif()
