# Image helpers for the device: grey image types and OpenCV-exact INTER_AREA resizing.
add_library(xfeat_image STATIC resize_area.cc)
target_include_directories(xfeat_image PRIVATE ${PROJECT_SOURCE_DIR})
# Bit-exact with OpenCV's float sums: no fused multiply-add (GCC fuses by default on aarch64).
target_compile_options(xfeat_image PRIVATE -ffp-contract=off)
