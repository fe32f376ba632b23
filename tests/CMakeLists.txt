# deal.II-style tests: NAME.cc or NAME.prm next to NAME[.mpirun=N].output.
set(TEST_LIBRARIES flotsam-core)
set(TEST_TARGET flotsam)
# Debug runs of the coupled tests take up to ~10 min on a loaded two-core
# machine; deal.II's default limit is 600 s.
set(TEST_TIME_LIMIT 1200)
add_subdirectory(core)
add_subdirectory(closures)
add_subdirectory(dem)
add_subdirectory(linear_algebra)
add_subdirectory(continuum)
add_subdirectory(coupling)
add_subdirectory(diagnostics)
add_subdirectory(app)
add_subdirectory(app_errors)
