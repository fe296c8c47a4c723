# Benchmarks: plain executables timed with std::chrono (no benchmark
# framework). Added by the top level when VSDM_BUILD_BENCH=ON (the default);
# build them in a Release build, see bench/README.md for the targets.
add_executable(bench_census bench_census.cpp)
target_link_libraries(bench_census PRIVATE vsdm_kernel)

add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE vsdm_io)

# Link geometry and Correction method 1 (vsdm untangle).
add_executable(bench_untangle bench_untangle.cpp)
target_link_libraries(bench_untangle PRIVATE vsdm_mapping)
add_executable(bench_link_kernel bench_link_kernel.cpp)
target_link_libraries(bench_link_kernel PRIVATE vsdm_io vsdm_kernel)

add_executable(bench_msdm bench_msdm.cpp)
target_link_libraries(bench_msdm PRIVATE vsdm_mapping)

# vSDM end to end on the phantom (issue 6's paper-scale target).
add_executable(bench_vsdm bench_vsdm.cpp)
target_link_libraries(bench_vsdm PRIVATE vsdm_mapping vsdm_organ)

# The preserving map (v4/v8) alone, from the states the pipeline hands it.
add_executable(bench_preserving bench_preserving.cpp)
target_link_libraries(bench_preserving PRIVATE vsdm_mapping vsdm_io)
