# libFuzzer targets for the inputs deburr reads from users (docs/TESTING.md,
# "Fuzzing"); built only with -DDEBURR_BUILD_FUZZERS=ON under clang, and run by
# scripts/fuzz.sh. The libraries they link are instrumented by the top-level
# CMakeLists.txt (-fsanitize=fuzzer-no-link,address,undefined).
set(DEBURR_FUZZERS job_toml job_json profile_csv genes settings generator_toml
  workpiece_manifest)

foreach(name IN LISTS DEBURR_FUZZERS)
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE deburr_core deburr_optimizer)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined ${DEBURR_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# Case paths in fuzzed job files are read relative to the repository's profiles.
target_compile_definitions(fuzz_job_toml PRIVATE DEBURR_PROFILES_DIR="${PROJECT_SOURCE_DIR}/profiles")
# A fuzzed manifest's workpieces name copies of the repository's profiles.
target_compile_definitions(fuzz_workpiece_manifest PRIVATE DEBURR_PROFILES_DIR="${PROJECT_SOURCE_DIR}/profiles")

list(TRANSFORM DEBURR_FUZZERS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_targets)
add_custom_target(fuzzers DEPENDS ${fuzz_targets})
