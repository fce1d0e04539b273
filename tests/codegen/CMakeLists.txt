# Tests of the offline generator (host only). One xfeat_add_test per area; append new ones below.

# codegen/io: zip, restricted unpickler, checkpoint and ONNX readers. The synthetic inputs come
# from tests/fuzz/seeds (xfeat_reader_fixtures), shared with the fuzzers.
xfeat_add_test(test_codegen_io
  SOURCES
    test_checkpoint_reader.cc
    test_onnx_reader.cc
    test_pickle_reader.cc
    test_zip_archive.cc
  LIBS xfeat_codegen_io xfeat_reader_fixtures)

xfeat_add_test(test_codegen_model SOURCES test_folded_model.cc LIBS xfeat_codegen_lib)

# The generator as the build runs it, on bad weights; libzip builds the doctored checkpoints.
xfeat_add_test(test_codegen_cli SOURCES test_codegen_cli.cc LIBS xfeat_codegen_io xfeat_reader_fixtures)
target_compile_definitions(test_codegen_cli PRIVATE XFEAT_CODEGEN_PATH="$<TARGET_FILE:xfeat-codegen>")
add_dependencies(test_codegen_cli xfeat-codegen)

# Kernel selection per op and ISA, the weight layouts it implies, the emitted kernel calls and
# how each op is split over threads.
xfeat_add_test(test_codegen_kernel_selection SOURCES test_kernel_selection.cc test_op_split.cc LIBS xfeat_codegen_lib)
