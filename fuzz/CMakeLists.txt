# libFuzzer harnesses for the input paths (INKGRID_FUZZ, clang only): tools/fuzz.sh builds them
# with AddressSanitizer and UndefinedBehaviorSanitizer and runs each on its seed corpus.
foreach(harness fuzz_scene_json fuzz_obj)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE inkgrid::io inkgrid_warnings)
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${harness} PRIVATE
                             INKGRID_FUZZ_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/assets")
endforeach()
