# Parameter files that must be rejected: run through a wrapper that copies
# the file into the run folder (so messages name it without a machine path),
# prints the exit status, and fails if the application did not.
add_executable(flotsam-expect-failure expect_failure.cc)
target_link_libraries(flotsam-expect-failure flotsam-core)
deal_ii_setup_target(flotsam-expect-failure)
set(TEST_TARGET flotsam-expect-failure)
deal_ii_pickup_tests()
