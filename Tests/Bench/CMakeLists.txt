# Benchmarks: executables that print measurements; they assert nothing and are not tests.
add_executable(RayQueryBench RayQueryBench.cpp)
target_link_libraries(RayQueryBench PRIVATE VisCacheTestSupport embree)

# The cost model: ns per lookup, decision, record and statistics against ns per shadow ray.
add_executable(CostModelBench CostModelBench.cpp)
target_link_libraries(CostModelBench PRIVATE VisCacheTestSupport)

# VisCache table throughput: lookups and inserts, uniform keys and heavy contention.
add_executable(VisCacheBench VisCacheBench.cpp)
target_link_libraries(VisCacheBench PRIVATE VisCacheTestSupport)

# The scale and translation sweep (docs/DESIGN-NOTES.md, "Scale-free numerics"): prints its table.
add_executable(ScaleSweepBench ScaleSweepBench.cpp)
target_link_libraries(ScaleSweepBench PRIVATE VisCacheTestSupport)
