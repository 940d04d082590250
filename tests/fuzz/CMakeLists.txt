# The libFuzzer target over the case parser and dw_sim_create_from_string (fuzz_case.cpp),
# built only in the sanitizer build (DUSTWAKE_BUILD_FUZZERS, clang).
#
# Corpora: seeds/ (small valid cases and a few invalid ones) and the examples' cases, copied
# at configure time into the build's working corpus (where the fuzzer adds what it finds, so
# the source tree is never written); regression/ holds inputs that once failed, each fixed.
add_executable(fuzz_case fuzz_case.cpp ${PROJECT_SOURCE_DIR}/tests/sanitizer_options.cpp)
target_include_directories(fuzz_case PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(fuzz_case PRIVATE ${DUSTWAKE_WARNINGS})
target_link_options(fuzz_case PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_case PRIVATE dustwake dustwake_c)

set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(GLOB _example_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.toml
     ${PROJECT_SOURCE_DIR}/examples/*/*.toml)
file(GLOB _seed_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds/*)
file(MAKE_DIRECTORY ${_corpus} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
file(COPY ${_example_cases} ${_seed_cases} DESTINATION ${_corpus})

# One input may take at most 30 s (-timeout; the budgeted creations take well under 1 s in a
# release build, a trimmed seed up to 10 s under the sanitizers on a loaded 2-core machine) and
# the process 2 GiB (-rss_limit_mb, also the largest single allocation): beyond either is a
# hang or a runaway allocation, reported with the input that caused it.
set(_fuzz_limits -timeout=30 -rss_limit_mb=2048 -max_len=4096
    -dict=${CMAKE_CURRENT_SOURCE_DIR}/case.dict
    -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/)

# Every kept input once: the regression corpus, the seeds and the examples.
add_test(NAME "fuzz: regression corpus"
  COMMAND fuzz_case ${_fuzz_limits} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/regression ${_corpus})
# 60 s of fuzzing from the corpus (DUSTWAKE_FUZZ_SECONDS), with the regression inputs too.
set(DUSTWAKE_FUZZ_SECONDS 60 CACHE STRING "Seconds the CTest 'fuzz: run' fuzzes for")
add_test(NAME "fuzz: run"
  COMMAND fuzz_case ${_fuzz_limits} -max_total_time=${DUSTWAKE_FUZZ_SECONDS}
          -print_final_stats=1 ${_corpus} ${CMAKE_CURRENT_SOURCE_DIR}/regression)
set_tests_properties("fuzz: regression corpus" "fuzz: run" PROPERTIES LABELS "sanitize;fuzz")
set_tests_properties("fuzz: regression corpus" PROPERTIES TIMEOUT 300)
math(EXPR _fuzz_timeout "${DUSTWAKE_FUZZ_SECONDS} + 120")
set_tests_properties("fuzz: run" PROPERTIES TIMEOUT ${_fuzz_timeout})
