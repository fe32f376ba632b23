deal_ii_pickup_tests()
# The bubble statistics of scripts/bubble-statistics on synthetic fields with
# known bubbles (its --self-test; Debian's python3 with numpy).
add_test(NAME diagnostics/bubble_statistics
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/bubble-statistics --self-test)
