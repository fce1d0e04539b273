xfeat_add_test(test_xfeat_cli SOURCES test_xfeat_cli.cc LIBS xfeat_platform)
target_compile_definitions(test_xfeat_cli PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_xfeat_cli xfeat)
