// A folder in the system's temporary directory for the files one test program writes.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace inkgrid::test {

class ScratchDir {
  public:
    /// Makes (if need be) the folder `name` in the temporary directory.
    explicit ScratchDir(const std::string& name)
        : path_(std::filesystem::temp_directory_path() / name) {
        std::filesystem::create_directories(path_);
    }

    const std::filesystem::path& path() const { return path_; }

    /// Writes `text` byte for byte to the file `name` in the folder; returns its path.
    std::filesystem::path write(const std::string& name, const std::string& text) const {
        const auto file = path_ / name;
        std::ofstream(file, std::ios::binary) << text;
        return file;
    }

  private:
    std::filesystem::path path_;
};

} // namespace inkgrid::test
