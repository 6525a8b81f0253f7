// libFuzzer harness: bytes as an OBJ file, and optionally its MTL file, through the real loader,
// load_obj(). The input is the OBJ text, then, after a line "#%MTL", the text of fuzz.mtl, which
// the OBJ can name with "mtllib fuzz.mtl". Both are written to a private temporary folder, since
// load_obj() reads files. InputError is fine; crashes, sanitizer reports, other exceptions,
// leaks and timeouts are bugs.
#include "io/input_error.h"
#include "io/obj_loader.h"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace {

/// A folder of this process's own, made on the first input and removed at exit.
const std::filesystem::path& work_dir() {
    static const std::filesystem::path dir = [] {
        std::string pattern = (std::filesystem::temp_directory_path() / "inkgrid-fuzz-XXXXXX");
        if (!::mkdtemp(pattern.data())) std::abort();
        std::atexit([] { std::filesystem::remove_all(work_dir()); });
        return std::filesystem::path(pattern);
    }();
    return dir;
}

void write_file(const std::filesystem::path& path, std::string_view text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), std::streamsize(text.size()));
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view input(reinterpret_cast<const char*>(data), size);
    constexpr std::string_view kSeparator = "\n#%MTL\n";
    const std::size_t split = input.find(kSeparator);
    const std::string_view obj = input.substr(0, split);
    const std::string_view mtl = split == std::string_view::npos
                                     ? std::string_view()
                                     : input.substr(split + kSeparator.size());
    const std::filesystem::path& dir = work_dir();
    write_file(dir / "fuzz.obj", obj);
    write_file(dir / "fuzz.mtl", mtl);
    try {
        inkgrid::load_obj(dir / "fuzz.obj");
    } catch (const inkgrid::InputError&) {
    }
    return 0;
}
