add_executable(inkgrid inkgrid.cpp progress.cpp)
target_link_libraries(inkgrid PRIVATE inkgrid::io inkgrid::renderer CLI11::CLI11 inkgrid_warnings)
target_compile_definitions(inkgrid PRIVATE INKGRID_VERSION="${PROJECT_VERSION}")
install(TARGETS inkgrid)
