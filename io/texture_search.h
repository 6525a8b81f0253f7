// Where an MTL file's texture is: models from other machines name their textures by paths that
// only made sense there (C:\Users\...\wood.png, textures\wood.png, WOOD.PNG for wood.png).
#pragma once

#include <filesystem>
#include <string>

namespace inkgrid {

struct FoundTexture {
    std::filesystem::path path;
    bool as_written = true; ///< false: found by the search below, which a warning should say
};

/// The texture an MTL file in `folder` names `name` (after map_Kd): `folder / name` where that
/// exists; else the same with its backslashes read as folder separators; else a file of its base
/// name (after the last / or \) in `folder` or in one of its immediate subfolders (in name
/// order), the same case first, then any case. When none is there, `folder / name` as written,
/// for the error to name.
FoundTexture find_mtl_texture(const std::filesystem::path& folder, const std::string& name);

} // namespace inkgrid
