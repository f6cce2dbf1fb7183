# Benchmarks: executables that print measurements; they assert nothing and are not tests.
add_executable(RayQueryBench RayQueryBench.cpp)
target_link_libraries(RayQueryBench PRIVATE VisCacheTestSupport embree)
