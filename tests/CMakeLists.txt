find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main is the slowest file to compile (most of all in the sanitizer build): once for
# all three test programs.
add_library(test_main OBJECT main.cpp)
target_link_libraries(test_main PUBLIC Catch2::Catch2 PRIVATE inkgrid_warnings)

# Unit tests of the hatch library: GLM only, like the library.
add_executable(test_hatch test_pattern.cpp test_hatch_formulas.cpp)
target_link_libraries(test_hatch PRIVATE inkgrid::hatch test_main inkgrid_warnings)
catch_discover_tests(test_hatch)

# Renders, scene files and images in-process.
add_executable(test_render test_render_invariants.cpp test_phong.cpp test_scene_loader.cpp
                           test_image_file.cpp test_input_validation.cpp test_antialiasing.cpp
                           test_regression.cpp test_outlines.cpp test_outline_settings.cpp
                           test_self_intersection.cpp test_resource_limits.cpp test_mip_pyramid.cpp
                           test_unit_pow.cpp test_output_file.cpp test_sampling.cpp test_image_buffer.cpp
                           test_texture_sampler.cpp test_shadow_terminator.cpp test_srgb8.cpp
                           test_model_scene.cpp test_vertex_normals.cpp test_image_rows.cpp test_cutouts.cpp test_camera.cpp test_opacity.cpp test_cylinder.cpp
                           render_helpers.cpp image_compare.cpp)
target_link_libraries(test_render PRIVATE inkgrid::io inkgrid::renderer OpenImageIO::OpenImageIO
                                          nlohmann_json::nlohmann_json test_main inkgrid_warnings)
target_compile_definitions(test_render PRIVATE INKGRID_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_compile_definitions(test_render PRIVATE INKGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(test_render)

# Preloaded into inkgrid by a test, to have the system refuse its threads.
add_library(refuse_threads MODULE refuse_threads.cpp)
target_link_libraries(refuse_threads PRIVATE ${CMAKE_DL_LIBS} inkgrid_warnings)

# The command line as a user runs it: exit codes, messages, files written or not.
add_executable(test_cli test_cli.cpp test_cli_runtime.cpp test_bad_inputs.cpp test_bench_cli.cpp)
target_link_libraries(test_cli PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json
                                       test_main inkgrid_warnings)
target_compile_definitions(test_cli PRIVATE INKGRID_EXE="$<TARGET_FILE:inkgrid>"
                                            INKGRID_BENCH_EXE="$<TARGET_FILE:inkgrid-bench>"
                                            INKGRID_REFUSE_THREADS="$<TARGET_FILE:refuse_threads>"
                                            INKGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli inkgrid inkgrid-bench refuse_threads)
# Every run has its own 60 s timeout; this one is the whole corpus, should the binary hang.
catch_discover_tests(test_cli PROPERTIES TIMEOUT 300)
