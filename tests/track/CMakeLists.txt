# Tracker: RANSAC on synthetic geometry (homography; fundamental matrix from a 3-D scene), track
# invariants on synthetic sequences, reference-frame mode, real golden features (TUM pair against
# the MNN goldens and ground-truth poses; graffiti against the HPatches homography), and (own
# binary, it replaces operator new) no allocation per frame.
xfeat_add_test(test_track
  SOURCES
    geometric_verifier_test.cc
    tracker_test.cc
    tracker_golden_test.cc
    lk_tracker_test.cc
  LIBS xfeat_track xfeat_platform)
xfeat_add_test(test_track_no_allocation SOURCES tracker_no_allocation_test.cc LIBS xfeat_track)
