xfeat_add_test(test_extractor SOURCES test_extractor.cc LIBS xfeat_runtime xfeat_model)
# Its own binary: it replaces the global allocation functions.
xfeat_add_test(test_no_allocation SOURCES test_no_allocation.cc LIBS xfeat_runtime xfeat_model)
# The static pool the graph's layers split over, and results identical at 1 to 4 threads.
xfeat_add_test(test_thread_pool SOURCES test_thread_pool.cc LIBS xfeat_threads)
xfeat_add_test(test_thread_invariance SOURCES test_thread_invariance.cc LIBS xfeat_runtime xfeat_model xfeat_platform)
# Extractor(graph, arena, bytes): the caller's arena. Its own binary: it counts allocations too.
xfeat_add_test(test_caller_arena SOURCES test_caller_arena.cc LIBS xfeat_runtime xfeat_model)
