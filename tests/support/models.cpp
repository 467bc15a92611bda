#include "support/models.h"

#include <unistd.h>

#include <atomic>
#include <cstdlib>

namespace ws::test {

std::filesystem::path shared_models_dir() {
  if (const char* env = std::getenv("WS_MODELS_DIR"); env && *env) return env;
  const std::filesystem::path p = std::filesystem::path(WS_SOURCE_DIR) / ".." / "shared" / "models";
  return std::filesystem::is_directory(p) ? p : std::filesystem::path();
}

std::filesystem::path shared_model(const std::string& file_name) {
  const std::filesystem::path dir = shared_models_dir();
  if (dir.empty()) return {};
  const std::filesystem::path p = dir / file_name;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

std::filesystem::path bundled_spot() {
  return std::filesystem::path(WS_SOURCE_DIR) / "data" / "models" / "spot.obj";
}

std::filesystem::path temp_dir(const std::string& tag) {
  static std::atomic<int> counter{0};
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("wiresculpt_test_" + tag + "_" + std::to_string(getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace ws::test
