// Default options of the sanitizer runtimes for the sanitizer build's test programs (the C
// API suite and the fuzz targets): the runtimes call these before main, and ASAN_OPTIONS /
// UBSAN_OPTIONS in the environment still override them. Any report ends the process with a
// non-zero status, so ctest and libFuzzer see it as a failure; a report's stack is printed.
extern "C" {

const char* __asan_default_options() {
  return "halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:"
         "strict_string_checks=1:check_initialization_order=1";
}

const char* __ubsan_default_options() { return "halt_on_error=1:print_stacktrace=1"; }

}  // extern "C"
