#include "io/texture_search.h"

#include <algorithm>
#include <cctype>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace inkgrid {

namespace {

namespace fs = std::filesystem;

/// Subfolders of the model's folder that are searched at most: the search must stay quick in a
/// folder of thousands (a download folder).
constexpr std::size_t kMostSubfolders = 64;

bool is_there(const fs::path& path) {
    std::error_code ignored;
    return fs::exists(path, ignored);
}

bool equal_ignoring_case(std::string_view a, std::string_view b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](unsigned char x, unsigned char y) {
               return std::tolower(x) == std::tolower(y);
           });
}

/// What `folder` holds ("" is the current folder), in name order: each entry's name, and
/// whether it is a folder. Empty where the folder cannot be read.
std::vector<std::pair<std::string, bool>> listing(const fs::path& folder) {
    std::vector<std::pair<std::string, bool>> entries;
    std::error_code error;
    for (fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, error), end;
         !error && it != end; it.increment(error)) {
        std::error_code ignored;
        entries.emplace_back(it->path().filename().string(), it->is_directory(ignored));
    }
    std::sort(entries.begin(), entries.end());
    return entries;
}

/// The folder and its first kMostSubfolders subfolders, in name order.
std::vector<fs::path> folders_to_search(const fs::path& folder) {
    std::vector<fs::path> folders{folder};
    for (const auto& [name, is_folder] : listing(folder))
        if (is_folder && folders.size() <= kMostSubfolders) folders.push_back(folder / name);
    return folders;
}

} // namespace

FoundTexture find_mtl_texture(const fs::path& folder, const std::string& name) {
    const fs::path as_written = folder / name;
    if (is_there(as_written)) return {as_written, true};
    std::string forward = name;
    std::replace(forward.begin(), forward.end(), '\\', '/');
    // A drive path (C:/...) means nothing here; a relative one may name the folders right.
    const bool drive = forward.size() > 1 && forward[1] == ':';
    if (forward != name && !drive && is_there(folder / forward)) return {folder / forward, false};

    const std::string base = forward.substr(forward.rfind('/') + 1);
    if (base.empty() || base == "." || base == "..") return {as_written, true};
    const std::vector<fs::path> folders = folders_to_search(folder);
    for (const fs::path& f : folders)
        if (fs::path candidate = f / base; is_there(candidate)) return {candidate, false};
    for (const fs::path& f : folders)
        for (const auto& entry : listing(f))
            if (equal_ignoring_case(entry.first, base)) return {f / entry.first, false};
    return {as_written, true};
}

} // namespace inkgrid
