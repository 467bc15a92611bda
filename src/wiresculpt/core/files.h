// Writing output files so that a failure or a cancel never leaves a partial file, and making
// output folders. Failures throw ws::OutputError with the path and the operating system's reason.
#pragma once

#include <filesystem>
#include <string_view>

namespace ws {

// Writes `contents` to `path` atomically: a temporary file in the same folder, then a rename.
// Throws OutputError naming the path and the reason (no space, no permission, ...).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Creates the folder (and its parents) when it does not exist. Throws OutputError when the path
// exists and is not a folder, or when it cannot be created.
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace ws
