# Test cases that time the viewer against the clock (frames waited for a step, how far playback
# went in a number of frames) run alone: beside another test using both cores they measure the
# other test's load (seen once in session 15, beside the 150 s stability sweep). Read by ctest
# after the discovered cases (tests/CMakeLists.txt, TEST_INCLUDE_FILES), so the names exist.
set_tests_properties("playback in the window waits on no step once prefetch is warm"
                     PROPERTIES RUN_SERIAL TRUE)
