add_executable(inkgrid inkgrid.cpp byte_size.cpp interrupt.cpp progress.cpp pattern_chart.cpp
                       model_sheet.cpp)
target_link_libraries(inkgrid PRIVATE inkgrid::io inkgrid::renderer CLI11::CLI11 OpenImageIO::OpenImageIO
                                      inkgrid_warnings)
target_compile_definitions(inkgrid PRIVATE INKGRID_VERSION="${PROJECT_VERSION}")
install(TARGETS inkgrid)

# The benchmark harness (docs/benchmarks.md).
add_executable(inkgrid-bench inkgrid_bench.cpp bench_workloads.cpp)
target_link_libraries(inkgrid-bench PRIVATE inkgrid::io inkgrid::renderer CLI11::CLI11
                                            nlohmann_json::nlohmann_json inkgrid_warnings)
