file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(beatfield_tests ${test_sources})
target_link_libraries(beatfield_tests PRIVATE beatfield::studies GTest::gtest_main)
# Real anatomy and ECG data live beside the repository (../shared/data), never inside it.
get_filename_component(BEATFIELD_SHARED_DATA ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(beatfield_tests PRIVATE BEATFIELD_SHARED_DATA="${BEATFIELD_SHARED_DATA}"
  BEATFIELD_EXE="$<TARGET_FILE:beatfield>" BEATFIELD_TEST_CACHE="${PROJECT_BINARY_DIR}/test-cache"
  BEATFIELD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(beatfield_tests beatfield)
include(GoogleTest)
# 20 minutes a test: the coarse dynamic beat unloads the heart from scratch in a fresh cache, and
# shares the 2 cores with the other tests (it timed out at 10 minutes with a beat beside them).
# One thread a test: `ctest -j2` already keeps both cores busy, and two tests on two threads each
# fight for them (OpenBLAS's idle threads spin in sched_yield). The coarse dynamic beat's first
# 26 ms from fresh caches took 365 s alone on two threads and 387 s on one, so one thread a test
# nearly doubles the suite's throughput. tests/threads_test.cpp sets two threads itself.
gtest_discover_tests(beatfield_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200
  ENVIRONMENT "OMP_NUM_THREADS=1;OPENBLAS_NUM_THREADS=1")
