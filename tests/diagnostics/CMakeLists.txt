deal_ii_pickup_tests()
# The bubble statistics of scripts/bubble-statistics on synthetic fields with
# known bubbles (its --self-test; Debian's python3 with numpy).
add_test(NAME diagnostics/bubble_statistics
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/bubble-statistics --self-test)
# The statistics of scripts/amr-study (batch-means errors, the dominant
# frequency, agreement within two combined errors) on synthetic signals
# with known answers (its --self-test).
add_test(NAME diagnostics/amr_study_statistics
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/amr-study --self-test)
# The within-run slope of the forces against height and the forces carried
# to a common height (scripts/forces-at-height) on synthetic runs with a
# known slope and a known offset (its --self-test).
add_test(NAME diagnostics/forces_at_height
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/forces-at-height --self-test)
# The particles on the distributor of scripts/distributor-particles on a
# synthetic run: counts per class, who stayed and who left, the mean
# vertical forces per weight on and above the plate, and the medium's
# vertical velocity interpolated between node rows (its --self-test).
add_test(NAME diagnostics/distributor_particles
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/distributor-particles --self-test)
