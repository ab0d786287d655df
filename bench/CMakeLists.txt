# Google Benchmark micro-benchmarks of the hot paths (octree build, both searches).
add_executable(groundstar_microbench planner_bench.cpp octree_build_bench.cpp)
target_link_libraries(groundstar_microbench PRIVATE groundstar::planner groundstar::worlds
                                                   benchmark::benchmark)
groundstar_warnings(groundstar_microbench)
