topomatch_layer_tests(geodesic DEPS topomatch_geodesic)

# The searches again with the kernels of lesser CPUs (common/cpu.h): each
# instruction set has its own sweep and arc-test kernels, all exact.
foreach(isa avx2 baseline)
  gtest_discover_tests(test_geodesic TEST_PREFIX "${isa}." TEST_FILTER "Sweep.*:DistanceOrder.*:Dijkstra.*:SearchModes.*"
                       DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TOPOMATCH_MAX_CPU_ISA=${isa} LABELS geodesic)
endforeach()
