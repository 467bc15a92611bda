#include "wiresculpt/core/files.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

#include "wiresculpt/core/error.h"

namespace ws {

std::atomic<int>& writes_in_progress() {
  static std::atomic<int> n{0};
  return n;
}

void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  const std::filesystem::path tmp =
      dir / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw OutputError(path.string(), why);
  };
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) fail(std::strerror(errno));
  errno = 0;
  const std::size_t written = std::fwrite(contents.data(), 1, contents.size(), f);
  const int write_errno = errno;
  const bool flushed = std::fflush(f) == 0;
  const int flush_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != contents.size() || !flushed || !closed)
    fail(std::strerror(write_errno ? write_errno : (flush_errno ? flush_errno : EIO)));
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

void prepare_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw OutputError(dir.string(), "exists and is not a folder");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string(), "cannot create the folder: " + ec.message());
}

}  // namespace ws
