# libFuzzer targets (docs/reliability.md, "Input domains, limits and fuzzing"): built with
# -DROLLSIM_FUZZ=ON by clang; tools/fuzz TARGET SECONDS builds and runs one.
set(ROLLSIM_FUZZ_TARGETS config scenario set_vary csv units)
foreach(target IN LISTS ROLLSIM_FUZZ_TARGETS)
  add_executable(fuzz_${target} fuzz_${target}.c)
  target_link_libraries(fuzz_${target} PRIVATE rollsim_cli)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${target} PRIVATE
    ROLLSIM_CONFIGS="${CMAKE_SOURCE_DIR}/configs")
endforeach()
