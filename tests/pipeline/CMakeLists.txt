# The pipeline library's own pieces (the track loop itself is tested through the CLI and
# TrackSession): the --draw pictures, and tracks that do not depend on the thread count.
xfeat_add_test(test_track_drawing SOURCES track_drawing_test.cc LIBS xfeat_pipeline)
xfeat_add_test(test_track_session_threads SOURCES track_session_threads_test.cc LIBS xfeat_pipeline)
