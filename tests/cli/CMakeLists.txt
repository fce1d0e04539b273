# The `xfeat` program run as a user runs it (XFEAT_CLI_PATH: the built binary).
find_package(Threads REQUIRED)

xfeat_add_test(test_xfeat_cli SOURCES test_xfeat_cli.cc LIBS xfeat_platform)
target_compile_definitions(test_xfeat_cli PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_xfeat_cli xfeat)

# `xfeat track` on TUM fr2_desk: stream invariants, formats, modes, bad input, the TCP sink.
xfeat_add_test(test_track_cli SOURCES test_track_cli.cc LIBS xfeat_platform xfeat_stream Threads::Threads)
target_compile_definitions(test_track_cli PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_track_cli xfeat)

# SIGINT/SIGTERM during `xfeat track` to a file, a pipe and TCP: a clean stop on a whole frame.
xfeat_add_test(test_track_signals SOURCES test_track_signals.cc LIBS xfeat_stream Threads::Threads)
target_compile_definitions(test_track_signals PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_track_signals xfeat)

# `xfeat track --star`: XFeat* reference-frame tracking on a few TUM frames (minutes under qemu,
# so its own ctest entry with its own timeout).
xfeat_add_test(test_track_cli_star SOURCES test_track_cli_star.cc LIBS xfeat_platform xfeat_stream)
target_compile_definitions(test_track_cli_star PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_track_cli_star xfeat)

# `xfeat match` on the graffiti golden pair.
xfeat_add_test(test_match_cli SOURCES test_match_cli.cc LIBS xfeat_platform)
target_compile_definitions(test_match_cli PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>")
add_dependencies(test_match_cli xfeat)

# Rendered scene (scripts/make_synthetic_sequence.py, python3 + numpy) -> `xfeat track`: no shared data.
xfeat_add_test(test_synthetic_tracking SOURCES test_synthetic_tracking.cc LIBS xfeat_stream)
target_compile_definitions(test_synthetic_tracking PRIVATE XFEAT_CLI_PATH="$<TARGET_FILE:xfeat>"
  XFEAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_synthetic_tracking xfeat)
