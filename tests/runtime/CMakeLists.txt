xfeat_add_test(test_extractor SOURCES test_extractor.cc LIBS xfeat_runtime xfeat_model)
# Its own binary: it replaces the global allocation functions.
xfeat_add_test(test_no_allocation SOURCES test_no_allocation.cc LIBS xfeat_runtime xfeat_model)
