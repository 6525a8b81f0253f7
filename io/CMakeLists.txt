# Input and output: scene JSON, OBJ/MTL meshes, image files. Loaders throw InputError; only the
# apps decide to exit.

# The built-in default scene is assets/scenes/kitchen.json, compiled in.
set(default_scene ${PROJECT_SOURCE_DIR}/assets/scenes/kitchen.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_scene})
file(READ ${default_scene} INKGRID_DEFAULT_SCENE_JSON)
include(GNUInstallDirs)
set(INKGRID_SOURCE_SCENES ${PROJECT_SOURCE_DIR}/assets/scenes)
set(INKGRID_INSTALLED_SCENES ${CMAKE_INSTALL_FULL_DATADIR}/inkgrid/scenes)
configure_file(default_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp @ONLY)

add_library(inkgrid_io
  json_fields.cpp outline_reader.cpp style_reader.cpp obj_checker.cpp obj_loader.cpp scene_loader.cpp
  image_file.cpp srgb8.cpp output_file.cpp input_file.cpp printable_text.cpp json_document.cpp texture_file.cpp
  model_scene.cpp cylinder_mesh.cpp far_hatching.cpp plain_number.cpp texture_search.cpp vertex_normals.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp)
add_library(inkgrid::io ALIAS inkgrid_io)
target_include_directories(inkgrid_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(inkgrid_io
  PUBLIC inkgrid::renderer nlohmann_json::nlohmann_json
  PRIVATE tinyobjloader::tinyobjloader OpenImageIO::OpenImageIO
          inkgrid_warnings)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/inkgrid)
