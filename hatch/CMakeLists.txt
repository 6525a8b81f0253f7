# The hatch library: Hall's slab grid and pattern table. Depends on GLM alone.
add_library(inkgrid_hatch pattern.cpp hatch.cpp ink_lanes.cpp)
add_library(inkgrid::hatch ALIAS inkgrid_hatch)
target_include_directories(inkgrid_hatch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(inkgrid_hatch PUBLIC glm::glm PRIVATE inkgrid_warnings)
