# Weight-file readers of the offline generator: torch.save zip checkpoints (restricted
# unpickler, never executes code) and ONNX exports, both into canonical XFeat tensor names.
find_package(PkgConfig REQUIRED)
# GLOBAL: the test fixtures (tests/fuzz/seeds) write zips with libzip too.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)
find_package(Protobuf REQUIRED)  # ONNX's onnx_proto target links protobuf::libprotobuf
find_package(ONNX REQUIRED)      # onnx_proto carries ONNX_NAMESPACE=onnx and ONNX_ML=1

add_library(xfeat_codegen_io STATIC
  checkpoint_reader.cc
  file_bytes.cc
  layer_assignment.cc
  onnx_batchnorm.cc
  onnx_conv_layers.cc
  onnx_export_names.cc
  onnx_fine_matcher.cc
  onnx_graph_view.cc
  onnx_reader.cc
  onnx_tensor.cc
  pickle_opcodes.cc
  pickle_reader.cc
  pickle_value.cc
  torch_storage_type.cc
  zip_archive.cc)
target_include_directories(xfeat_codegen_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_codegen_io PUBLIC xfeat_codegen_model onnx_proto PRIVATE PkgConfig::LIBZIP)

if(XFEAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "XFEAT_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++")
  endif()
  # Coverage feedback and sanitizers must reach the readers, not only the fuzz entry points.
  target_compile_options(xfeat_codegen_io PRIVATE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(xfeat_codegen_io INTERFACE -fsanitize=address,undefined)
endif()
