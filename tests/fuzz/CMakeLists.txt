# Fuzzing every parser of untrusted bytes: the weight readers (codegen/io) and the runtime's inputs.
#   XFEAT_FUZZ=ON (clang only): libFuzzer targets fuzz_checkpoint_reader, fuzz_onnx_reader and
#     fuzz_pickle_reader (the unpickler alone: inside a zip, CRCs stop most mutations);
#     fuzz_image_file (PNG/JPEG/PNM through io::decode_gray_image), fuzz_pnm_decode,
#     fuzz_exif_orientation, fuzz_jsonl_parser, fuzz_binary_decoder (match streams),
#     fuzz_frame_converter (raw/V4L2 frames), fuzz_source_uri (--source/--out URIs) and
#     fuzz_http_request (the live view's requests: bytes from the network); plus
#     xfeat_write_fuzz_seeds for their corpora; run_fuzzers.sh builds and runs them.
#   otherwise: the same entry points linked with replay_main.cc, run by ctest as
#     fuzz_seed_replay over generated seeds and fixed mutations of them.
# xfeat_reader_fixtures (seeds/) also builds the synthetic inputs of tests/codegen.

add_library(xfeat_reader_fixtures STATIC
  seeds/onnx_model_builder.cc
  seeds/pickle_writer.cc
  seeds/http_request_seeds.cc
  seeds/seed_corpus.cc
  seeds/tiny_checkpoint.cc
  seeds/zip_writer.cc)
target_include_directories(xfeat_reader_fixtures PUBLIC ${PROJECT_SOURCE_DIR})
# The image and stream seeds are made with the project's encoders and libjpeg-turbo.
target_sources(xfeat_reader_fixtures PRIVATE seeds/untrusted_input_seeds.cc)
target_include_directories(xfeat_reader_fixtures PRIVATE ${XFEAT_JPEG_INCLUDE_DIR})
target_link_libraries(xfeat_reader_fixtures PUBLIC xfeat_codegen_io xfeat_capture xfeat_stream
                      PRIVATE PkgConfig::LIBZIP ${XFEAT_JPEG_LIBRARY})

set(weight_readers checkpoint_reader onnx_reader pickle_reader)
set(input_parsers image_file pnm_decode exif_orientation jsonl_parser binary_decoder frame_converter
    source_uri http_request)
set(fuzzed_readers ${weight_readers} ${input_parsers})

if(XFEAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "XFEAT_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++")
  endif()
  set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  target_compile_options(xfeat_reader_fixtures PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  # Coverage feedback and sanitizers must reach the parsers, not only the fuzz entry points
  # (codegen/io/CMakeLists.txt does the same for the weight readers).
  foreach(lib xfeat_image xfeat_platform xfeat_capture xfeat_stream)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
    target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  endforeach()
  set(fuzzer_targets xfeat_write_fuzz_seeds)
  foreach(reader IN LISTS fuzzed_readers)
    add_executable(fuzz_${reader} fuzz_${reader}.cc)
    target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    if(reader IN_LIST weight_readers)
      target_link_libraries(fuzz_${reader} PRIVATE xfeat_codegen_io)
    else()
      target_link_libraries(fuzz_${reader} PRIVATE xfeat_capture xfeat_stream xfeat_platform xfeat_http_request)
    endif()
    list(APPEND fuzzer_targets fuzz_${reader})
  endforeach()
  # Coverage feedback and sanitizers inside the request parser, not only in its entry point.
  target_compile_options(xfeat_http_request PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  add_executable(xfeat_write_fuzz_seeds write_seeds_main.cc)
  target_link_libraries(xfeat_write_fuzz_seeds PRIVATE xfeat_reader_fixtures)
  add_custom_target(xfeat_fuzzers DEPENDS ${fuzzer_targets})
else()
  set(replay_commands "")
  foreach(reader IN LISTS fuzzed_readers)
    add_executable(fuzz_${reader}_replay fuzz_${reader}.cc replay_main.cc)
    target_link_libraries(fuzz_${reader}_replay PRIVATE xfeat_reader_fixtures xfeat_http_request)
    list(APPEND replay_commands "\"$<TARGET_FILE:fuzz_${reader}_replay>\"")
  endforeach()
  list(JOIN replay_commands " && " replay_chain)
  add_test(NAME fuzz_seed_replay COMMAND sh -c "${replay_chain}")
  set_tests_properties(fuzz_seed_replay PROPERTIES TIMEOUT 300)
endif()
