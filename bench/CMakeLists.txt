# `xfeat bench`: timing as numbers, linked into the CLI.
add_library(xfeat_bench STATIC bench_command.cc match_bench.cc star_bench.cc)
target_link_libraries(xfeat_bench PUBLIC xfeat_cli_support xfeat_runtime xfeat_star xfeat_model)
