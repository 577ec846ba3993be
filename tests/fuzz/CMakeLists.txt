# libFuzzer targets (clang only; configure with -DCMAKE_CXX_COMPILER=clang++ -DUMBRA_BUILD_FUZZ=ON,
# see tools/fuzz.sh). Each target is one entry point of the library fed arbitrary bytes; the
# libraries themselves get coverage instrumentation through umbra_sanitize (-fsanitize=fuzzer-no-link).
# Inputs that once crashed are replayed in the normal suite by tests/fuzz_regressions_test.cpp.
add_custom_target(fuzz)
function(umbra_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} umbra_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz fuzz_${name})
endfunction()

umbra_add_fuzzer(scenario umbra::scenario)
umbra_add_fuzzer(mesh umbra::scenario)
umbra_add_fuzzer(clip umbra_projection_internal)
umbra_add_fuzzer(tle umbra::flight)
umbra_add_fuzzer(oem umbra::flight)
umbra_add_fuzzer(aem umbra::flight)
find_package(Boost 1.74 CONFIG REQUIRED)
umbra_add_fuzzer(serve umbra::serve Boost::headers)
