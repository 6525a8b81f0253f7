// libFuzzer harness: bytes as scene JSON through the real loader, parse_scene(). InputError is
// the loader's answer to bad input and fine; anything else, a crash, a sanitizer report, another
// exception escaping, a leak or a timeout, is a bug. Relative paths (meshes, textures) resolve
// in fuzz/assets, which holds a small OBJ with an MTL and a texture for the seeds to name.
#include "io/input_error.h"
#include "io/scene_loader.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        inkgrid::parse_scene(text, "fuzz.json", INKGRID_FUZZ_ASSETS);
    } catch (const inkgrid::InputError&) {
    }
    return 0;
}
