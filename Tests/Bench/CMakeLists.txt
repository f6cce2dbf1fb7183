# Benchmarks: executables that print measurements; they assert nothing and are not tests.
add_executable(RayQueryBench RayQueryBench.cpp)
target_link_libraries(RayQueryBench PRIVATE VisCacheTestSupport embree)

# VisCache table throughput: lookups and inserts, uniform keys and heavy contention.
add_executable(VisCacheBench VisCacheBench.cpp)
target_link_libraries(VisCacheBench PRIVATE VisCacheTestSupport)
