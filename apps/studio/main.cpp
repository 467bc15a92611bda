// wiresculpt-studio: the desktop app over the wiresculpt library (docs/studio.md).
//   wiresculpt-studio [MODEL] [--script FILE.json] [--screenshot FILE.png] [--window WxH]
//                     [--frame-times FILE.json]
// Exit codes: 0 success, 2 an action, option or file failed (the message says which), 1 no window.
#include <cstdio>
#include <cstring>
#include <string>

#include "app.h"

namespace {

void usage() {
  std::puts(
      "usage: wiresculpt-studio [MODEL] [--script FILE.json] [--screenshot FILE.png]\n"
      "                         [--window WxH] [--frame-times FILE.json]\n"
      "  MODEL              a mesh to open (OBJ, OFF, PLY, STL, glTF)\n"
      "  --script FILE      replay the actions of FILE (a JSON array, docs/studio.md), then exit\n"
      "  --screenshot FILE  write the window as PNG after the other actions, then exit\n"
      "  --window WxH       window size in pixels (default 1280x800)\n"
      "  --frame-times FILE write the frame times of the script's orbits (ms) as JSON");
}

}  // namespace

int main(int argc, char** argv) {
  ws::studio::AppOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "wiresculpt-studio: error: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (a == "--script") {
      o.script = value("--script");
    } else if (a == "--screenshot") {
      o.screenshot = value("--screenshot");
    } else if (a == "--frame-times") {
      o.frame_times = value("--frame-times");
    } else if (a == "--window") {
      const char* v = value("--window");
      int w = 0, h = 0;
      char extra = 0;
      if (std::sscanf(v, "%dx%d%c", &w, &h, &extra) != 2 || w < 320 || h < 240 || w > 8192 ||
          h > 8192) {
        std::fprintf(stderr,
                     "wiresculpt-studio: error: --window must be WIDTHxHEIGHT (320x240 to "
                     "8192x8192), got '%s'\n",
                     v);
        return 2;
      }
      o.width = w;
      o.height = h;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "wiresculpt-studio: error: unknown option %s (see --help)\n", a.c_str());
      return 2;
    } else if (o.model.empty()) {
      o.model = a;
    } else {
      std::fprintf(stderr, "wiresculpt-studio: error: one model only (got %s)\n", a.c_str());
      return 2;
    }
  }
  return ws::studio::run_app(o);
}
