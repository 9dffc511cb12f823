find_package(benchmark REQUIRED)

# The bnb planner's first-step solve; `eisp bench` makes the full tables.
add_executable(bench_bnb bench_bnb.cpp)
target_link_libraries(bench_bnb PRIVATE eisp benchmark::benchmark)
target_compile_options(bench_bnb PRIVATE ${EISP_WARNINGS})
