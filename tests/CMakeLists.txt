# deal.II-style tests: NAME.cc or NAME.prm next to NAME[.mpirun=N].output.
set(TEST_LIBRARIES flotsam-core)
set(TEST_TARGET flotsam)
add_subdirectory(closures)
add_subdirectory(dem)
add_subdirectory(continuum)
add_subdirectory(coupling)
add_subdirectory(app)
add_subdirectory(app_errors)
