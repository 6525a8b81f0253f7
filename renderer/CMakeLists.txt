# The renderer: Embree scene, camera, Phong integrator with the hatch grid, tile-parallel on TBB.
add_library(inkgrid_renderer aov.cpp camera.cpp coverage_mask.cpp cutouts.cpp embree_scene.cpp
                             image_rows.cpp memory_budget.cpp mip_pyramid.cpp outline.cpp
                             outline_tracer.cpp render.cpp surface_hit.cpp texture_sampler.cpp
                             transparent.cpp)
add_library(inkgrid::renderer ALIAS inkgrid_renderer)
target_include_directories(inkgrid_renderer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(inkgrid_renderer
  PUBLIC inkgrid::hatch glm::glm
  PRIVATE embree TBB::tbb OpenImageIO::OpenImageIO inkgrid_warnings)
