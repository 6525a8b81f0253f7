add_executable(inkgrid inkgrid.cpp progress.cpp pattern_chart.cpp)
target_link_libraries(inkgrid PRIVATE inkgrid::io inkgrid::renderer CLI11::CLI11 OpenImageIO::OpenImageIO
                                      inkgrid_warnings)
target_compile_definitions(inkgrid PRIVATE INKGRID_VERSION="${PROJECT_VERSION}")
install(TARGETS inkgrid)
