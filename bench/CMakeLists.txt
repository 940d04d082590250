# Benchmarks (Google Benchmark), built with -DDUSTWAKE_BUILD_BENCH=ON where the library is
# installed (Debian: libbenchmark-dev); without it the build goes on without them.

# The dust velocity grid's accuracy and cost on the default case (a plain program: it runs a
# real wake for a minute, too long to repeat as a benchmark).
add_executable(velocity_grid_accuracy velocity_grid_accuracy.cpp)
target_include_directories(velocity_grid_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(velocity_grid_accuracy PRIVATE ${DUSTWAKE_WARNINGS})
target_link_libraries(velocity_grid_accuracy PRIVATE dustwake OpenMP::OpenMP_CXX)

# A 60 Hz frame loop with a time budget (dw_sim_step_budget()) against the plain loop on the
# default case and the realtime preset (a plain program over the C API: a trim and a few
# hundred steps of the full case, too long to repeat as a benchmark; not a test).
add_executable(frame_budget frame_budget.cpp)
target_compile_options(frame_budget PRIVATE ${DUSTWAKE_WARNINGS})
target_compile_definitions(frame_budget PRIVATE DUSTWAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(frame_budget PRIVATE dustwake_c)

find_package(benchmark CONFIG QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "dustwake: Google Benchmark not found, bench/ is not built")
  return()
endif()

add_executable(dustwake_bench bench_tree_field.cpp bench_kernel.cpp bench_step.cpp
               bench_realtime.cpp)
# The synthetic wake is the tests' (tests/helical_wake.hpp): benchmark and tests measure
# the same thing.
target_include_directories(dustwake_bench PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(dustwake_bench PRIVATE ${DUSTWAKE_WARNINGS})
# The FMA ceiling loop (bench_kernel.cpp) needs acc * x + y contracted into one FMA.
set_source_files_properties(bench_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
target_link_libraries(dustwake_bench PRIVATE dustwake benchmark::benchmark OpenMP::OpenMP_CXX)

# Smoke test (CTest label bench): the benchmarks build and run, at their smallest sizes and
# one iteration each where they allow it. No time is asserted: timings belong in
# bench/README.md, not in a test. About 10-20 s on 2 cores.
if(DUSTWAKE_BUILD_TESTS)
  add_test(NAME bench_smoke
    COMMAND dustwake_bench
            "--benchmark_filter=^(FmaCeiling/1/|Kernel/vec:[01]/wake:0/threads:1/|Tree/1000/30/|TreeBuild/6000/|Step/1000/1/|StepVsTurns/3/|RealTime/[01]/1/1000/2/0/)"
            --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke PROPERTIES LABELS bench TIMEOUT 120)
endif()
