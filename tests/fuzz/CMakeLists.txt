# Fuzzing the weight readers (codegen/io) and the live view's request parser (platform/view).
#   XFEAT_FUZZ=ON (clang only): libFuzzer targets fuzz_checkpoint_reader, fuzz_onnx_reader,
#     fuzz_pickle_reader (the unpickler alone: inside a zip, CRCs stop most mutations) and
#     fuzz_http_request (bytes from the network), plus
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
target_link_libraries(xfeat_reader_fixtures PUBLIC xfeat_codegen_io PRIVATE PkgConfig::LIBZIP)

set(fuzzed_readers checkpoint_reader onnx_reader pickle_reader http_request)

if(XFEAT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "XFEAT_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++")
  endif()
  set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  target_compile_options(xfeat_reader_fixtures PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  foreach(reader IN LISTS fuzzed_readers)
    add_executable(fuzz_${reader} fuzz_${reader}.cc)
    target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer ${fuzz_sanitizers})
    target_link_libraries(fuzz_${reader} PRIVATE xfeat_codegen_io xfeat_http_request)
  endforeach()
  # Coverage feedback and sanitizers inside the request parser, not only in its entry point.
  target_compile_options(xfeat_http_request PRIVATE -fsanitize=fuzzer-no-link ${fuzz_sanitizers})
  add_executable(xfeat_write_fuzz_seeds write_seeds_main.cc)
  target_link_libraries(xfeat_write_fuzz_seeds PRIVATE xfeat_reader_fixtures)
  add_custom_target(xfeat_fuzzers
    DEPENDS fuzz_checkpoint_reader fuzz_onnx_reader fuzz_pickle_reader fuzz_http_request xfeat_write_fuzz_seeds)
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
