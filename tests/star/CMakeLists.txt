# XFeat*: the dense extractor on the generated dense graphs, the generated fine_matcher against a
# naive MLP, the refinement arithmetic and reference-frame tracking with a stand-in MLP, the golden
# match_star matches of the three golden pairs, and (own binary, it replaces the allocation
# functions) no allocation per pair or tracked frame.
xfeat_add_test(test_star
  SOURCES
    dense_extractor_test.cc
    fine_matcher_test.cc
    star_matcher_test.cc
    star_reference_tracker_test.cc
    star_golden_test.cc
  LIBS xfeat_star xfeat_model xfeat_platform)
xfeat_add_test(test_star_no_allocation SOURCES star_no_allocation_test.cc LIBS xfeat_star xfeat_model)
