# Frame sources without hardware: a scripted fake V4L2 kernel, generated raw files, the shared
# TUM images. The allocation counter replaces global operator new/malloc: its own binary.
add_library(xfeat_capture_test_support STATIC fake_v4l2_device.cc)
target_include_directories(xfeat_capture_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_capture_test_support PUBLIC xfeat_capture GTest::gtest)

xfeat_add_test(test_capture
  SOURCES
    pixel_conversion_test.cc
    frame_source_uri_test.cc
    v4l2_source_test.cc
    v4l2_device_list_test.cc
    image_directory_source_test.cc
    raw_stream_source_test.cc
    capture_thread_test.cc
    libcamera_source_test.cc
  LIBS xfeat_capture xfeat_capture_test_support)

# Its own binary: the interrupt it raises is process-wide.
xfeat_add_test(test_capture_wait_interrupt
  SOURCES wait_interrupt_test.cc
  LIBS xfeat_capture xfeat_capture_test_support)

xfeat_add_test(test_capture_no_allocation
  SOURCES capture_no_allocation_test.cc
  LIBS xfeat_capture xfeat_capture_test_support)
