// Where the tests find their models: the shared test meshes (../shared/models beside the
// checkout, or $WS_MODELS_DIR) and the project's own data.
#pragma once

#include <filesystem>
#include <string>

namespace ws::test {

// The folder of shared test meshes, or an empty path when it is not there.
std::filesystem::path shared_models_dir();

// Full path of a shared model; the calling test is skipped (GTEST_SKIP in the caller via
// WS_REQUIRE_SHARED_MODEL) when the shared folder is missing.
std::filesystem::path shared_model(const std::string& file_name);

// The bundled demo model (data/models/spot.obj).
std::filesystem::path bundled_spot();

// A fresh empty temporary folder for one test, removed by the caller or left in /tmp.
std::filesystem::path temp_dir(const std::string& tag);

}  // namespace ws::test

#define WS_REQUIRE_SHARED_MODEL(var, name)                          \
  const std::filesystem::path var = ::ws::test::shared_model(name); \
  if (var.empty()) GTEST_SKIP() << "shared model " << (name) << " not available"
