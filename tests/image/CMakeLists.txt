# Image types, INTER_AREA resizing and image files (runtime/image + platform/io image readers).
xfeat_add_test(test_image
  SOURCES test_resize_area.cc test_resize_no_allocation.cc test_image_file.cc test_golden_inputs.cc
          test_hostile_images.cc
  LIBS xfeat_image xfeat_platform)
# JPEG fixtures are written with libjpeg-turbo (found by platform/).
target_include_directories(test_image PRIVATE ${XFEAT_JPEG_INCLUDE_DIR})
target_link_libraries(test_image PRIVATE ${XFEAT_JPEG_LIBRARY})
