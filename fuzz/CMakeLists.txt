# libFuzzer targets for every reader of user input (./bootstrap fuzz builds and runs them; see the README).
set(PASTEL_FUZZERS fuzz_image fuzz_region_presets fuzz_region_map fuzz_palette)
foreach(fuzzer ${PASTEL_FUZZERS})
  add_executable(${fuzzer} ${fuzzer}.cpp)
  target_link_libraries(${fuzzer} PRIVATE pastel_io)
  target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(pastel_fuzzers DEPENDS ${PASTEL_FUZZERS})
