// Writing output files so that a failure or a cancel never leaves a partial file, and making
// output folders. Failures throw ws::OutputError with the path and the operating system's reason.
#pragma once

#include <atomic>
#include <filesystem>
#include <string_view>

namespace ws {

// How many output-writing phases are under way in this process (see WritingFiles). A front end
// that ends the process on a cancel (the CLI's watchdog) waits while it is above zero, so every
// set of files is either complete or absent.
std::atomic<int>& writes_in_progress();

// Marks the phase in which a set of output files is written (scoped).
struct WritingFiles {
  WritingFiles() { ++writes_in_progress(); }
  ~WritingFiles() { --writes_in_progress(); }
  WritingFiles(const WritingFiles&) = delete;
  WritingFiles& operator=(const WritingFiles&) = delete;
};

// Writes `contents` to `path` atomically: a temporary file in the same folder, then a rename.
// Throws OutputError naming the path and the reason (no space, no permission, ...).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

// Creates the folder (and its parents) when it does not exist. Throws OutputError when the path
// exists and is not a folder, or when it cannot be created.
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace ws
