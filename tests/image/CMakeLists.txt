# Image types, INTER_AREA resizing and image files (runtime/image + platform/io image readers).
xfeat_add_test(test_image
  SOURCES test_resize_area.cc test_resize_no_allocation.cc test_image_file.cc test_golden_inputs.cc
  LIBS xfeat_image xfeat_platform)
# The JPEG fixture is written with stb_image_write (xfeat_stb: Debian's libstb, found by platform/).
target_link_libraries(test_image PRIVATE xfeat_stb)
