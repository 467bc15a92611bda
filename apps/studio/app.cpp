// The studio's window (app.h): panels, viewport interaction, scripts.
#define GL_GLEXT_PROTOTYPES 1
#define GLFW_INCLUDE_NONE
#include "app.h"

#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <thread>

#include "render.h"
#include "wiresculpt/core/error.h"
#include "wiresculpt/core/files.h"
#include "wiresculpt/pipeline/params.h"
#include "wiresculpt/route/wire_edit.h"

namespace ws::studio {

namespace {

constexpr float kPanelWidth = 380.0f;

enum class Tool { kOrbit, kAddSite, kRemoveSite, kDrag, kLock, kUnlock };
const char* const kToolNames[] = {"orbit",     "add site",   "remove site",
                                  "drag wire", "lock piece", "unlock piece"};
const char* tool_name(Tool t) { return kToolNames[static_cast<int>(t)]; }

struct Window;
Window* g_window = nullptr;  // for GLFW's callbacks

struct Window : ViewportHooks {
  AppOptions options;
  GLFWwindow* glfw = nullptr;
  Studio studio;
  Worker worker;
  std::unique_ptr<Renderer> renderer;
  DrawOptions draw;
  bool auto_run = true;
  bool true_gauge = false;
  float tube_lbar = 0.4f;  // tube radius in units of the mean edge length
  Tool tool = Tool::kOrbit;
  std::vector<std::string> log;
  std::map<std::string, nlohmann::json> pending;  // values set but not yet published
  std::map<std::string, std::string> text_buffers;
  std::string pack_dir = "studio-pack", export_path = "wire.obj";
  bool show_open = false;
  std::filesystem::path browse_dir = std::filesystem::current_path();
  char browse_path[1024] = "";
  std::vector<std::filesystem::path> drops;
  // Mouse.
  bool pressing = false, moved = false, dragging_wire = false;
  double press_x = 0, press_y = 0, last_x = 0, last_y = 0;
  int press_button = -1;
  std::vector<std::vector<double>> frame_ms;  // per orbit of a script
  float move_arc = 0.0f;
  std::optional<std::vector<std::string>> open_panels;  // set by a script's "panels" action
  float smoothness = 0.0f;

  int fb_w() const {
    int w, h;
    glfwGetFramebufferSize(glfw, &w, &h);
    return w;
  }
  int fb_h() const {
    int w, h;
    glfwGetFramebufferSize(glfw, &w, &h);
    return h;
  }
  int view_x() const { return static_cast<int>(kPanelWidth); }
  int view_w() const { return std::max(1, fb_w() - view_x()); }

  CameraMatrices matrices(const Published& p) const {
    return camera_matrices(studio.camera(), p.snapshot.get(), p.up, view_w(), fb_h());
  }

  // --- Jobs on the worker.
  void submit(const std::string& label, std::function<void(const Progress&)> job) {
    worker.submit(label, std::move(job));
  }
  void submit_set(const nlohmann::json& values) {
    for (auto it = values.begin(); it != values.end(); ++it) pending[it.key()] = it.value();
    // A slider dragged changes its value every frame: a newer value replaces the run of an older
    // one (a cancelled update leaves the session as it was; the value itself is set again).
    if (auto_run && worker.status().label == "set") worker.cancel();
    submit("set", [this, values](const Progress& pr) {
      studio.set(values);
      if (auto_run) studio.generate(pr);
    });
  }
  void open_model(const std::filesystem::path& file) {
    submit("open " + file.string(), [this, file](const Progress& pr) {
      studio.open(file, pr);
      if (auto_run && options.script.empty()) studio.generate(pr);
    });
  }

  // --- ViewportHooks (scripts).
  void orbit(double degrees, int frames) override {
    frame_ms.emplace_back();
    for (int i = 0; i < frames; ++i) {
      Camera c = studio.camera();
      c.azimuth_deg += degrees / frames;
      studio.set_camera(c);
      const auto t0 = std::chrono::steady_clock::now();
      frame();
      glFinish();
      frame_ms.back().push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  void screenshot(const std::filesystem::path& file) override {
    frame(/*swap=*/false);
    const std::vector<unsigned char> rgb = Renderer::read_pixels(fb_w(), fb_h());
    glfwSwapBuffers(glfw);
    write_png(file, rgb, fb_w(), fb_h());
  }
  // The chosen wire's spline samples projected to window pixels (x right, y down), each with
  // whether it is in sight (not behind the model: the depth buffer there is no nearer than the
  // tube around it), as JSON: what the screenshot tests compare the picture with.
  void wire_pixels(const std::filesystem::path& file) {
    frame(/*swap=*/false);
    auto p = studio.published();
    nlohmann::json pts = nlohmann::json::array();
    if (p->snapshot && p->snapshot->edited) {
      const CameraMatrices m = matrices(*p);
      const double radius = tube_radius(*p);
      const Eigen::MatrixX3d& s = p->snapshot->edited->candidate.samples;
      for (int i = 0; i < s.rows(); ++i) {
        const Vec3 q = s.row(i).transpose();
        const Vec2 px = to_screen(m, q);
        const auto hit = surface_at(*p, px.x(), px.y());
        const bool visible = hit && (q - m.eye).norm() - (*hit - m.eye).norm() < 3.0 * radius;
        pts.push_back({px.x(), px.y(), visible});
      }
    }
    glfwSwapBuffers(glfw);
    write_file_atomically(
        file,
        nlohmann::json({{"width", fb_w()}, {"height", fb_h()}, {"points", pts}}).dump() + "\n");
  }

  // --- Frames.
  void frame(bool swap = true) {
    glfwPollEvents();
    for (std::string& m : worker.take_messages()) log.push_back(std::move(m));
    if (!worker.busy()) pending.clear();
    for (const auto& f : drops) open_model(f);
    drops.clear();

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    auto p = studio.published();
    panels(*p);
    handle_viewport_input(*p);
    ImGui::Render();

    const int w = fb_w(), h = fb_h();
    glViewport(0, 0, w, h);
    glClearColor(0.12f, 0.12f, 0.14f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glViewport(view_x(), 0, view_w(), h);
    DrawOptions d = draw;
    d.tube_radius = tube_radius(*p);
    d.highlight_piece = hovered_piece(*p);
    renderer->draw(*p, matrices(*p), d);
    glViewport(0, 0, w, h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (swap) glfwSwapBuffers(glfw);
  }

  double tube_radius(const Published& p) const {
    const double lbar = p.snapshot ? p.snapshot->mean_edge_length : 1.0;
    if (true_gauge && p.snapshot && p.snapshot->edited) {
      // The real wire's radius at the make-it size: diameter / 2 over the scale (mm per unit).
      try {
        const FabricationParams fp = [&] {
          FabricationParams f;
          set_params(f, p.fabrication);
          return f;
        }();
        const Vec3 up = p.up == UpAxis::kZ ? Vec3::UnitZ() : Vec3::UnitY();
        const FabricateOptions o = fp.resolve(up);
        const Eigen::MatrixX3d& s = p.snapshot->edited->candidate.samples;
        const Vec3 ext = (s.colwise().maxCoeff() - s.colwise().minCoeff()).transpose();
        const double size = o.size.kind == SizeSpec::Kind::kHeight ? ext.dot(o.size.up.normalized())
                                                                   : ext.maxCoeff();
        if (size > 0) return 0.5 * o.wire_mm / (o.size.mm / size);
      } catch (const Error&) {
      }
    }
    return tube_lbar * lbar;
  }

  // --- Picking in the viewport (local pixel coordinates from the window's mouse position).
  std::optional<Vec3> surface_at(const Published& p, double mx, double my) const {
    return Renderer::pick(matrices(p), view_x(), view_w(), fb_h(), mx - view_x(), my);
  }
  Vec2 to_screen(const CameraMatrices& m, const Vec3& q) const {
    const Eigen::Vector4f c = m.view_projection() * Eigen::Vector4f(q.x(), q.y(), q.z(), 1.0f);
    return Vec2(view_x() + (c.x() / c.w() * 0.5 + 0.5) * view_w(),
                (1.0 - (c.y() / c.w() * 0.5 + 0.5)) * fb_h());
  }
  // The site of the chosen wire nearest the mouse (within 10 px), or -1.
  int site_near(const Published& p, double mx, double my) const {
    if (!p.snapshot || !p.snapshot->edited) return -1;
    const CameraMatrices m = matrices(p);
    int best = -1;
    double bd = 10.0;
    const auto& sites = p.snapshot->edited->wire.sites;
    for (std::size_t i = 0; i < sites.size(); ++i) {
      if (sites[i].removed) continue;
      const double dd = (to_screen(m, sites[i].landmark.position) - Vec2(mx, my)).norm();
      if (dd < bd) bd = dd, best = static_cast<int>(i);
    }
    return best;
  }
  // The piece (counted from the start) of the wire point nearest the mouse (within 10 px), or -1.
  int piece_near(const Published& p, double mx, double my) const {
    if (!p.snapshot || !p.snapshot->edited || !p.snapshot->model) return -1;
    static std::shared_ptr<const EditedCandidate> cached;  // held: its address stays its own
    static FlatWire flat;
    if (cached != p.snapshot->edited) {
      flat = flatten(p.snapshot->edited->wire, p.snapshot->model->working.mesh);
      cached = p.snapshot->edited;
    }
    const CameraMatrices m = matrices(p);
    int best = -1;
    double bd = 10.0;
    for (int i = 0; i < flat.points.rows(); ++i) {
      const double dd = (to_screen(m, flat.points.row(i).transpose()) - Vec2(mx, my)).norm();
      if (dd < bd) bd = dd, best = flat.piece_of[i];
    }
    return best;
  }
  int hovered_piece(const Published& p) const {
    if (tool != Tool::kLock && tool != Tool::kUnlock && tool != Tool::kDrag) return -1;
    if (ImGui::GetIO().WantCaptureMouse) return -1;
    double mx, my;
    glfwGetCursorPos(glfw, &mx, &my);
    return piece_near(p, mx, my);
  }

  void handle_viewport_input(const Published& p) {
    ImGuiIO& io = ImGui::GetIO();
    // Undo / redo.
    if (!io.WantTextInput && io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Z, false)) {
      if (io.KeyShift)
        submit("redo", [this](const Progress&) { studio.redo(); });
      else
        submit("undo", [this](const Progress&) { studio.undo(); });
    }
    double mx, my;
    glfwGetCursorPos(glfw, &mx, &my);
    if (!pressing && !io.WantCaptureMouse) {
      for (int b = 0; b < 3; ++b)
        if (ImGui::IsMouseClicked(b)) {
          pressing = true;
          moved = false;
          press_button = b;
          press_x = last_x = mx;
          press_y = last_y = my;
          dragging_wire = b == 0 && tool == Tool::kDrag && piece_near(p, mx, my) >= 0;
        }
      if (io.MouseWheel != 0.0f) {
        Camera c = studio.camera();
        c.zoom = std::clamp(c.zoom * std::pow(0.9, io.MouseWheel), 0.05, 20.0);
        studio.set_camera(c);
      }
    }
    if (!pressing) return;
    if (std::hypot(mx - press_x, my - press_y) > 3.0) moved = true;
    const double dx = mx - last_x, dy = my - last_y;
    last_x = mx;
    last_y = my;
    if (moved && !dragging_wire) {
      Camera c = studio.camera();
      const bool pan = press_button != 0 || io.KeyShift;
      if (pan) {
        const CameraMatrices m = matrices(p);
        const double k = 2.0 * m.radius * c.zoom / fb_h();
        c.pan += (-dx * k) * m.right + (dy * k) * m.up;
      } else {
        c.azimuth_deg -= dx * 0.4;
        c.elevation_deg = std::clamp(c.elevation_deg + dy * 0.4, -89.0, 89.0);
      }
      studio.set_camera(c);
    }
    if (ImGui::IsMouseReleased(press_button)) {
      pressing = false;
      if (press_button != 0) return;
      if (dragging_wire) {
        drop_wire(p, mx, my);
        dragging_wire = false;
        return;
      }
      if (moved) return;
      click(p, mx, my);
    }
  }

  // The end of a drag of the wire: through the surface point under the mouse. Returns whether
  // there was one.
  bool drop_wire(const Published& p, double mx, double my) {
    const auto q = surface_at(p, mx, my);
    if (q) submit("drag", [this, q = *q](const Progress&) { studio.drag(q); });
    return q.has_value();
  }

  // A click of the chosen tool at window pixel (mx, my); true when it found something to act on
  // and submitted the edit to the worker.
  bool click(const Published& p, double mx, double my) {
    switch (tool) {
      case Tool::kOrbit:
      case Tool::kDrag:
        return false;
      case Tool::kAddSite: {
        const auto q = surface_at(p, mx, my);
        if (!q) return false;
        submit("add site", [this, q = *q](const Progress&) { studio.add_site(q); });
        return true;
      }
      case Tool::kRemoveSite: {
        const int s = site_near(p, mx, my);
        if (s < 0) return false;
        submit("remove site", [this, s](const Progress&) { studio.remove_site(s); });
        return true;
      }
      case Tool::kLock:
      case Tool::kUnlock: {
        const int k = piece_near(p, mx, my);
        if (k < 0) return false;
        const bool lock = tool == Tool::kLock;
        submit(lock ? "lock" : "unlock",
               [this, k, lock](const Progress&) { lock ? studio.lock({k}) : studio.unlock({k}); });
        return true;
      }
    }
    return false;
  }

  // --- Panels.
  static std::string tooltip(const nlohmann::json& e) {
    std::string t = e.value("help", "") + "\n" + e.value("flag", "") + "  (default " +
                    e["default"].dump() + ")";
    if (e.contains("min") || e.contains("max"))
      t += "\nrange " + (e.contains("min") ? e["min"].dump() : std::string("-inf")) + " to " +
           (e.contains("max") ? e["max"].dump() : std::string("inf"));
    if (e.contains("stage")) t += "\nre-runs from: " + e["stage"].get<std::string>();
    return t;
  }

  // One widget per table entry; returns the new value when the user changed it.
  std::optional<nlohmann::json> param_widget(const nlohmann::json& e, const nlohmann::json& value) {
    const std::string key = e["key"];
    const std::string type = e["type"];
    const std::string label = key + "##" + e.value("group", "");
    std::optional<nlohmann::json> out;
    ImGui::PushID(key.c_str());
    const bool has_min = e.contains("min"), has_max = e.contains("max");
    const double lo = has_min ? e["min"].get<double>() : -1e300,
                 hi = has_max ? e["max"].get<double>() : 1e300;
    if (type == "number") {
      double v = value.is_number() ? value.get<double>() : 0.0;
      bool changed = false;
      if (value.is_null()) {
        bool on = false;
        if (ImGui::Checkbox(("auto " + key).c_str(), &on) && on)
          out = e["default"].is_null() ? nlohmann::json(lo > -1e299 ? lo : 0.0) : e["default"];
      } else {
        if (has_min && has_max && hi - lo <= 1000.0) {
          changed = ImGui::SliderScalar(key.c_str(), ImGuiDataType_Double, &v, &lo, &hi, "%.4g");
        } else {
          changed = ImGui::InputDouble(key.c_str(), &v, 0.0, 0.0, "%.6g",
                                       ImGuiInputTextFlags_EnterReturnsTrue);
        }
        if (changed) out = std::clamp(v, lo, hi);
      }
    } else if (type == "integer") {
      int v = value.is_number() ? value.get<int>() : 0;
      if (value.is_null()) {
        bool on = false;
        if (ImGui::Checkbox(("set " + key).c_str(), &on) && on)
          out = static_cast<int>(std::max(lo, 1.0));
      } else if (ImGui::InputInt(key.c_str(), &v, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue)) {
        out = static_cast<int>(std::clamp<double>(v, lo, hi));
      }
    } else if (type == "bool") {
      bool v = value.is_boolean() && value.get<bool>();
      if (ImGui::Checkbox(key.c_str(), &v)) out = v;
    } else if (type == "choice") {
      const auto& choices = e["choices"];
      std::string cur = value.is_string() ? value.get<std::string>() : "";
      if (ImGui::BeginCombo(key.c_str(), cur.c_str())) {
        for (const auto& c : choices) {
          const std::string s = c;
          if (ImGui::Selectable(s.c_str(), s == cur)) out = s;
        }
        ImGui::EndCombo();
      }
    } else {
      // Text and lists: edited as text (lists as JSON, text lists comma-separated).
      std::string shown;
      if (type == "text")
        shown = value.is_string() ? value.get<std::string>() : "";
      else if (type == "text list") {
        for (const auto& s : value) shown += (shown.empty() ? "" : ", ") + s.get<std::string>();
      } else {
        shown = value.dump();
      }
      std::string& buf = text_buffers[key];
      if (!ImGui::IsAnyItemActive() || buf.empty()) buf = shown;
      char tmp[512];
      std::snprintf(tmp, sizeof tmp, "%s", buf.c_str());
      if (ImGui::InputText(key.c_str(), tmp, sizeof tmp, ImGuiInputTextFlags_EnterReturnsTrue)) {
        buf = tmp;
        if (type == "text") {
          out = buf;
        } else if (value.is_array() && (value.empty() || value[0].is_string()) &&
                   buf.find('[') == std::string::npos) {
          nlohmann::json a = nlohmann::json::array();
          std::size_t start = 0;
          while (start <= buf.size()) {
            // "AZ,EL" views hold a comma: split on ", " only.
            const std::size_t comma = buf.find(", ", start);
            std::string part =
                buf.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            while (!part.empty() && part.front() == ' ') part.erase(part.begin());
            if (!part.empty()) a.push_back(part);
            if (comma == std::string::npos) break;
            start = comma + 2;
          }
          out = a;
        } else {
          nlohmann::json j = nlohmann::json::parse(buf, nullptr, false);
          if (j.is_discarded())
            log.push_back("error: " + key + ": not valid JSON");
          else
            out = j;
        }
      }
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip(e).c_str());
    ImGui::PopID();
    return out;
  }

  void param_panel(const nlohmann::json& table, const nlohmann::json& values, bool fabrication) {
    std::string group;
    bool open = false;
    for (const auto& e : table) {
      const std::string g = e.value("group", "");
      if (g != group) {
        group = g;
        open = ImGui::TreeNodeEx(g.c_str(), ImGuiTreeNodeFlags_DefaultOpen);
        if (open) ImGui::TreePop();  // the entries follow, indented by hand
      }
      if (!open) continue;
      const std::string key = e["key"];
      nlohmann::json v = values.contains(key) ? values[key] : e["default"];
      if (auto it = pending.find(key); it != pending.end()) v = it->second;
      ImGui::Indent();
      if (auto nv = param_widget(e, v)) {
        if (fabrication) {
          pending[key] = *nv;
          submit("make-it option", [this, k = key, val = *nv](const Progress&) {
            studio.set_fabrication({{k, val}});
          });
        } else {
          submit_set({{key, *nv}});
        }
      }
      ImGui::Unindent();
    }
  }

  bool header(const char* name, bool default_open) {
    if (open_panels)
      ImGui::SetNextItemOpen(std::find(open_panels->begin(), open_panels->end(), name) !=
                             open_panels->end());
    return ImGui::CollapsingHeader(name, default_open ? ImGuiTreeNodeFlags_DefaultOpen : 0);
  }

  void panels(const Published& p) {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, static_cast<float>(fb_h())));
    ImGui::Begin("WireSculpt Studio", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    status_line(p);
    if (header("Model", true)) model_panel(p);
    if (header("View", true)) view_panel(p);
    if (header("Parameters", false)) {
      ImGui::Checkbox("re-run automatically", &auto_run);
      if (!auto_run && ImGui::Button("Generate"))
        submit("generate", [this](const Progress& pr) { studio.generate(pr); });
      static const nlohmann::json table = param_table_json();
      param_panel(table["generate"], p.params, false);
    }
    if (header("Candidates", true)) candidates_panel(p);
    if (header("Edit", true)) edit_panel(p);
    if (header("Make it", false)) make_panel(p);
    if (header("Messages", false)) {
      for (auto it = log.rbegin(); it != log.rend(); ++it) ImGui::TextWrapped("%s", it->c_str());
    }
    ImGui::End();
    if (show_open) open_dialog();
  }

  void status_line(const Published& p) {
    const Worker::Status s = worker.status();
    if (!s.label.empty()) {
      ImGui::Text("%s: %s", s.label.c_str(), s.stage.c_str());
      ImGui::ProgressBar(static_cast<float>(s.fraction), ImVec2(-80, 0));
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) worker.cancel();
    } else if (auto e = worker.last_error()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
      ImGui::TextWrapped("%s", e->c_str());
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled(
          "%s", p.stale.empty() ? "ready" : "ready (not generated with these parameters yet)");
    }
    ImGui::Separator();
  }

  void model_panel(const Published& p) {
    ImGui::TextWrapped("%s", p.model_file.empty() ? "No model: open one or drop a file here"
                                                  : p.model_file.string().c_str());
    if (p.snapshot && p.snapshot->model)
      ImGui::Text("working mesh %d vertices, %d faces",
                  p.snapshot->model->working.mesh.num_vertices(),
                  p.snapshot->model->working.mesh.num_faces());
    if (ImGui::Button("Open...")) {
      show_open = true;
      std::snprintf(browse_path, sizeof browse_path, "%s", browse_dir.string().c_str());
    }
    ImGui::SameLine();
    if (ImGui::BeginCombo("##recent", "Recent", ImGuiComboFlags_NoPreview)) {
      for (const auto& r : recent_files())
        if (ImGui::Selectable(r.string().c_str())) open_model(r);
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    ImGui::TextDisabled("Recent");
  }

  void open_dialog() {
    ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_FirstUseEver);
    ImGui::Begin("Open a model", &show_open);
    if (ImGui::InputText("folder or file", browse_path, sizeof browse_path,
                         ImGuiInputTextFlags_EnterReturnsTrue)) {
      std::filesystem::path t = browse_path;
      std::error_code ec;
      if (std::filesystem::is_directory(t, ec)) {
        browse_dir = t;
      } else {
        open_model(t);
        show_open = false;
      }
    }
    if (ImGui::Button("..")) {
      browse_dir = browse_dir.parent_path();
      std::snprintf(browse_path, sizeof browse_path, "%s", browse_dir.string().c_str());
    }
    ImGui::BeginChild("files");
    std::error_code ec;
    std::vector<std::filesystem::directory_entry> entries;
    for (const auto& e : std::filesystem::directory_iterator(browse_dir, ec)) entries.push_back(e);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      return a.path().filename() < b.path().filename();
    });
    for (const auto& e : entries) {
      const std::string name = e.path().filename().string();
      if (name.empty() || name[0] == '.') continue;
      std::error_code ec2;
      if (e.is_directory(ec2)) {
        if (ImGui::Selectable((name + "/").c_str())) {
          browse_dir = e.path();
          std::snprintf(browse_path, sizeof browse_path, "%s", browse_dir.string().c_str());
        }
      } else {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
        if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl" && ext != ".gltf" &&
            ext != ".glb")
          continue;
        if (ImGui::Selectable(name.c_str())) {
          open_model(e.path());
          show_open = false;
        }
      }
    }
    ImGui::EndChild();
    ImGui::End();
  }

  void view_panel(const Published& p) {
    static const std::pair<const char*, const char*> presets[] = {
        {"Front", "front"}, {"Right", "right"}, {"Back", "back"},
        {"Left", "left"},   {"Top", "top"},     {"Bottom", "bottom"}};
    for (std::size_t i = 0; i < std::size(presets); ++i) {
      if (i) ImGui::SameLine();
      if (ImGui::SmallButton(presets[i].first)) {
        studio.set_view(parse_view(presets[i].second));
      }
    }
    const Camera c = studio.camera();
    ImGui::Text("camera %s", c.direction().name.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Reset")) studio.set_camera(Camera{});
    ImGui::Checkbox("feature lines", &draw.feature_lines);
    ImGui::SameLine();
    ImGui::Checkbox("sites", &draw.sites);
    ImGui::SameLine();
    ImGui::Checkbox("wire", &draw.wire);
    ImGui::Checkbox("tight spots (red) and contacts (magenta)", &draw.markers);
    ImGui::Checkbox("true gauge", &true_gauge);
    if (!true_gauge) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(150);
      ImGui::SliderFloat("tube (x mean edge)", &tube_lbar, 0.05f, 2.0f, "%.2f");
    }
    if (ImGui::Button("Generate from this view")) {
      submit("generate from view", [this](const Progress& pr) { studio.generate_from_view(pr); });
    }
    ImGui::SameLine();
    if (ImGui::Button("Collect view")) studio.collect_view();
    ImGui::SameLine();
    if (ImGui::Button("Clear")) studio.clear_views();
    if (!p.collected_views.empty()) {
      std::string s;
      for (const auto& v : p.collected_views) s += (s.empty() ? "" : "; ") + v.name;
      ImGui::TextWrapped("collected: %s", s.c_str());
    }
    if (p.params.contains("view"))
      ImGui::TextDisabled("designed from: %s", p.params["view"].dump().c_str());
  }

  void candidates_panel(const Published& p) {
    if (!p.snapshot || !p.snapshot->candidates || p.snapshot->candidates->empty()) {
      ImGui::TextDisabled("no candidates yet");
      return;
    }
    const auto& cands = *p.snapshot->candidates;
    int sel = std::max(1, p.selected);
    if (ImGui::SliderInt("candidate", &sel, 1, static_cast<int>(cands.size())))
      submit("select", [this, sel](const Progress&) { studio.select(sel); });
    const CameraMatrices m = matrices(p);
    const float tw = 104, th = 88;
    for (std::size_t i = 0; i < cands.size(); ++i) {
      const Candidate& c = cands[i];
      if (i % 3) ImGui::SameLine();
      ImGui::BeginGroup();
      const ImVec2 o = ImGui::GetCursorScreenPos();
      const bool chosen = static_cast<int>(i) + 1 == p.selected;
      ImGui::PushID(static_cast<int>(i));
      if (ImGui::InvisibleButton("thumb", ImVec2(tw, th)))
        submit("select",
               [this, r = static_cast<int>(i) + 1](const Progress&) { studio.select(r); });
      ImGui::PopID();
      ImDrawList* dl = ImGui::GetWindowDrawList();
      dl->AddRectFilled(o, ImVec2(o.x + tw, o.y + th),
                        chosen ? IM_COL32(70, 60, 40, 255) : IM_COL32(40, 42, 48, 255));
      // The wire seen from the camera, fitted into the thumbnail.
      const Eigen::MatrixX3d& s = c.samples;
      std::vector<ImVec2> pts;
      float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
      const int step = std::max<int>(1, static_cast<int>(s.rows() / 160));  // a thumbnail's detail
      for (int k = 0; k < s.rows(); k += step) {
        const Vec3 q = s.row(k).transpose();
        const float x = static_cast<float>((q - m.eye).dot(m.right));
        const float y = static_cast<float>(-(q - m.eye).dot(m.up));
        pts.emplace_back(x, y);
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
      const float sc =
          std::min((tw - 8) / std::max(x1 - x0, 1e-9f), (th - 8) / std::max(y1 - y0, 1e-9f));
      for (ImVec2& q : pts)
        q = ImVec2(o.x + 4 + (q.x - x0) * sc + (tw - 8 - (x1 - x0) * sc) / 2,
                   o.y + 4 + (q.y - y0) * sc + (th - 8 - (y1 - y0) * sc) / 2);
      if (!pts.empty())
        dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(242, 115, 20, 255),
                        ImDrawFlags_Closed, 1.5f);
      dl->AddText(ImVec2(o.x + 3, o.y + 2), IM_COL32(220, 220, 220, 255),
                  std::to_string(i + 1).c_str());
      ImGui::Text("E %.3g cov %.0f%%", c.energy.E, 100.0 * c.metrics.feature_coverage);
      ImGui::Text("L %.4g", c.metrics.wire_length);
      ImGui::EndGroup();
    }
  }

  void edit_panel(const Published& p) {
    if (!p.snapshot || !p.snapshot->edited) {
      ImGui::TextDisabled("choose a candidate to edit");
      return;
    }
    const EditedCandidate& e = *p.snapshot->edited;
    ImGui::Text("candidate %d: E %.4g  length %.4g  coverage %.0f%%", e.rank, e.candidate.energy.E,
                e.candidate.metrics.wire_length, 100.0 * e.candidate.metrics.feature_coverage);
    ImGui::Text("%d pieces, %zu edits", e.wire.num_pieces(), e.edits.size());
    int t = static_cast<int>(tool);
    for (int i = 0; i < 6; ++i) {
      if (i % 3) ImGui::SameLine();
      ImGui::RadioButton(kToolNames[i], &t, i);
    }
    tool = static_cast<Tool>(t);
    ImGui::TextDisabled("left drag: orbit, right drag or shift: pan, wheel: zoom");
    ImGui::SetNextItemWidth(120);
    ImGui::InputFloat("arc", &move_arc, 0.0f, 0.0f, "%.3g");
    ImGui::SameLine();
    if (ImGui::Button("Move start"))
      submit("move start", [this, a = move_arc](const Progress&) { studio.move_start(a); });
    if (smoothness <= 0.0f) smoothness = static_cast<float>(e.smoothness);
    ImGui::SetNextItemWidth(160);
    ImGui::SliderFloat("##smooth", &smoothness, 0.0f, 100.0f, "%.1f");
    ImGui::SameLine();
    if (ImGui::Button("Set smoothness"))
      submit("smoothness", [this, v = smoothness](const Progress&) { studio.set_smoothness(v); });
    ImGui::BeginDisabled(!p.can_undo);
    if (ImGui::Button("Undo (Ctrl+Z)")) submit("undo", [this](const Progress&) { studio.undo(); });
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!p.can_redo);
    if (ImGui::Button("Redo (Ctrl+Shift+Z)"))
      submit("redo", [this](const Progress&) { studio.redo(); });
    ImGui::EndDisabled();
    ImGui::Text("markers: %zu tight spots, %zu contacts", p.markers.tight_spots.size(),
                p.markers.contacts.size());
  }

  void make_panel(const Published& p) {
    static const nlohmann::json table = param_table_json();
    param_panel(table["fabrication"], p.fabrication, true);
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s", pack_dir.c_str());
    if (ImGui::InputText("pack folder", buf, sizeof buf)) pack_dir = buf;
    ImGui::BeginDisabled(p.selected == 0);
    if (ImGui::Button("Write the pack"))
      submit("fabricate", [this, d = pack_dir](const Progress& pr) { studio.fabricate(d, pr); });
    std::snprintf(buf, sizeof buf, "%s", export_path.c_str());
    if (ImGui::InputText("export file", buf, sizeof buf)) export_path = buf;
    ImGui::TextDisabled(".obj .ma .usda: the curve; .stl .ply .off: the tube");
    if (ImGui::Button("Export"))
      submit("export", [this, f = export_path](const Progress& pr) { studio.export_file(f, pr); });
    ImGui::EndDisabled();
    if (!p.report.is_null()) {
      ImGui::Separator();
      ImGui::Text("pack in %s", p.report_dir.string().c_str());
      for (auto it = p.report.begin(); it != p.report.end(); ++it) {
        if (it.value().is_number())
          ImGui::Text("%s: %.4g", it.key().c_str(), it.value().get<double>());
        else if (it.value().is_array())
          ImGui::Text("%s: %zu", it.key().c_str(), it.value().size());
      }
    }
  }
};

void drop_callback(GLFWwindow*, int count, const char** paths) {
  if (g_window)
    for (int i = 0; i < count; ++i) g_window->drops.emplace_back(paths[i]);
}

}  // namespace

int run_app(const AppOptions& options) {
  if (!glfwInit()) {
    std::fputs("wiresculpt-studio: error: cannot open a window (no display?)\n", stderr);
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* glfw =
      glfwCreateWindow(options.width, options.height, "WireSculpt Studio", nullptr, nullptr);
  if (!glfw) {
    std::fputs("wiresculpt-studio: error: cannot make an OpenGL 3.3 window\n", stderr);
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(glfw);
  glfwSwapInterval(options.script.empty() && options.screenshot.empty() ? 1 : 0);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(glfw, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int code = 0;
  {
    auto w = std::make_unique<Window>();
    g_window = w.get();
    w->options = options;
    w->glfw = glfw;
    w->renderer = std::make_unique<Renderer>();
    glfwSetDropCallback(glfw, drop_callback);

    // While the engine works the window keeps drawing, at about 30 frames a second so that the
    // frames do not take the worker's processor.
    auto wait = [&] {
      while (w->worker.busy()) {
        w->frame();
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
      }
      w->frame();
    };
    if (!options.model.empty()) {
      w->open_model(options.model);
      if (!options.script.empty() || !options.screenshot.empty()) wait();
    }
    if (!options.script.empty()) {
      try {
        const nlohmann::json script = read_script(options.script);
        std::size_t background = script.size();  // a background generate under way
        auto finish_background = [&] {
          if (background == script.size()) return true;
          wait();
          const std::size_t b = background;
          background = script.size();
          if (auto e = w->worker.last_error()) {
            std::fprintf(stderr, "wiresculpt-studio: %s: %s\n", options.script.string().c_str(),
                         script_failure(b, script[b], *e).c_str());
            code = 2;
            return false;
          }
          return true;
        };
        for (std::size_t i = 0; i < script.size() && code == 0; ++i) {
          const nlohmann::json& a = script[i];
          const std::string key = a.is_object() && a.size() == 1 ? a.begin().key() : "";
          try {
            if (key == "screenshot" || key == "orbit" || key == "view") {
              w->studio.run(a, w.get());
            } else if (key == "panels") {
              // Which panels are open (the others are closed), for the documentation's pictures.
              w->open_panels = a["panels"].get<std::vector<std::string>>();
              w->frame();
              w->open_panels.reset();
            } else if (key == "keys") {
              // A key chord as the keyboard sends it ("ctrl+z", "ctrl+shift+z"): the presses and
              // releases go through the same callback GLFW calls, then frames are drawn, so the
              // viewport's shortcuts run exactly as for a real key press.
              const std::string chord = a["keys"].is_string() ? a["keys"].get<std::string>() : "";
              std::vector<int> keys;
              std::size_t from = 0;
              for (;;) {
                const std::size_t plus = chord.find('+', from);
                const std::string name = chord.substr(from, plus - from);
                keys.push_back(name == "ctrl"    ? GLFW_KEY_LEFT_CONTROL
                               : name == "shift" ? GLFW_KEY_LEFT_SHIFT
                               : name.size() == 1 && name[0] >= 'a' && name[0] <= 'z'
                                   ? GLFW_KEY_A + (name[0] - 'a')
                                   : -1);
                if (keys.back() < 0)
                  throw OptionError("keys", "keys: unknown key \"" + name + "\" in \"" + chord +
                                                "\" (ctrl, shift, a-z joined by +)");
                if (plus == std::string::npos) break;
                from = plus + 1;
              }
              int mods = 0;
              for (int k : keys) {
                ImGui_ImplGlfw_KeyCallback(w->glfw, k, 0, GLFW_PRESS, mods);
                mods |= k == GLFW_KEY_LEFT_CONTROL ? GLFW_MOD_CONTROL
                        : k == GLFW_KEY_LEFT_SHIFT ? GLFW_MOD_SHIFT
                                                   : 0;
              }
              w->frame();
              for (auto k = keys.rbegin(); k != keys.rend(); ++k)
                ImGui_ImplGlfw_KeyCallback(w->glfw, *k, 0, GLFW_RELEASE, mods);
              w->frame();
              wait();
              if (auto e = w->worker.last_error()) throw OptionError("keys", *e);
            } else if (key == "drop") {
              // Files dropped on the window, through the callback GLFW calls for a drop.
              const nlohmann::json& v = a["drop"];
              if (!v.is_array() || v.empty() ||
                  !std::all_of(v.begin(), v.end(), [](const auto& x) { return x.is_string(); }))
                throw OptionError("drop", "drop needs a list of file paths");
              std::vector<std::string> paths;
              for (const auto& x : v) paths.push_back(x.get<std::string>());
              std::vector<const char*> c_paths;
              for (const std::string& path : paths) c_paths.push_back(path.c_str());
              drop_callback(w->glfw, static_cast<int>(c_paths.size()), c_paths.data());
              w->frame();
              wait();
              if (auto e = w->worker.last_error()) throw OptionError("drop", *e);
            } else if (key == "click") {
              // A click of the chosen tool at window pixel [x, y] (x right, y down), picked on
              // the frame drawn now, exactly as the mouse's click is.
              const nlohmann::json& v = a["click"];
              if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
                throw OptionError("click", "click needs window pixels [x, y]");
              w->frame(/*swap=*/false);
              const bool acted =
                  w->click(*w->studio.published(), v[0].get<double>(), v[1].get<double>());
              glfwSwapBuffers(w->glfw);
              if (!acted && w->tool != Tool::kOrbit)
                throw OptionError(
                    "click", "nothing to " + std::string(tool_name(w->tool)) + " at that pixel");
              wait();
              if (auto e = w->worker.last_error()) throw OptionError("click", *e);
            } else if (key == "drag_wire") {
              // The drag-wire tool's gesture: press on the wire at [x0, y0], release on the
              // surface at [x1, y1] (window pixels), picked as the mouse's are.
              const nlohmann::json& v = a["drag_wire"];
              if (!v.is_array() || v.size() != 4)
                throw OptionError("drag_wire", "drag_wire needs window pixels [x0, y0, x1, y1]");
              w->frame(/*swap=*/false);
              const auto pub = w->studio.published();
              if (w->piece_near(*pub, v[0].get<double>(), v[1].get<double>()) < 0)
                throw OptionError("drag_wire", "no wire at the press");
              if (!w->drop_wire(*pub, v[2].get<double>(), v[3].get<double>()))
                throw OptionError("drag_wire", "no surface at the release");
              glfwSwapBuffers(w->glfw);
              wait();
              if (auto e = w->worker.last_error()) throw OptionError("drag_wire", *e);
            } else if (key == "show") {
              // The viewport's overlays, as the View panel's boxes: wire, feature_lines, sites,
              // markers.
              const nlohmann::json& v = a["show"];
              if (!v.is_object()) throw OptionError("show", "show takes {\"wire\": false, ...}");
              for (auto it = v.begin(); it != v.end(); ++it) {
                bool* flag = it.key() == "wire"            ? &w->draw.wire
                             : it.key() == "feature_lines" ? &w->draw.feature_lines
                             : it.key() == "sites"         ? &w->draw.sites
                             : it.key() == "markers"       ? &w->draw.markers
                                                           : nullptr;
                if (!flag || !it.value().is_boolean())
                  throw OptionError("show", "show: unknown overlay or not true/false: " + it.key());
                *flag = it.value().get<bool>();
              }
            } else if (key == "tool") {
              const std::string t = a["tool"].is_string() ? a["tool"].get<std::string>() : "";
              const auto* it = std::find(std::begin(kToolNames), std::end(kToolNames), t);
              if (it == std::end(kToolNames))
                throw OptionError("tool", "unknown tool \"" + t + "\"");
              w->tool = static_cast<Tool>(it - std::begin(kToolNames));
            } else if (key == "wire_pixels") {
              w->wire_pixels(a.begin().value().get<std::string>());
            } else if (key == "generate" && a["generate"].is_object() &&
                       a["generate"].value("background", false)) {
              // Runs while the next viewport actions draw (the benchmark of frames while the
              // engine works); the next engine action waits for it.
              w->worker.submit(key, [&, a](const Progress& pr) { w->studio.run(a, w.get(), pr); });
              background = i;
            } else {
              if (!finish_background()) break;
              w->worker.submit(key, [&, a](const Progress& pr) { w->studio.run(a, w.get(), pr); });
              wait();
              if (auto e = w->worker.last_error()) {
                std::fprintf(stderr, "wiresculpt-studio: %s: %s\n", options.script.string().c_str(),
                             script_failure(i, a, *e).c_str());
                code = 2;
              }
            }
          } catch (...) {
            std::fprintf(stderr, "wiresculpt-studio: %s: %s\n", options.script.string().c_str(),
                         script_failure(i, a, describe_error(std::current_exception())).c_str());
            code = 2;
          }
        }
        if (code == 0) finish_background();
      } catch (const Error& e) {
        std::fprintf(stderr, "wiresculpt-studio: error: %s\n", e.what());
        code = 2;
      }
      w->worker.take_messages();
    }
    if (code == 0 && !options.screenshot.empty()) {
      wait();
      try {
        w->screenshot(options.screenshot);
      } catch (...) {
        std::fprintf(stderr, "wiresculpt-studio: %s\n",
                     describe_error(std::current_exception()).c_str());
        code = 2;
      }
    }
    if (code == 0 && !options.frame_times.empty()) {
      try {
        write_file_atomically(options.frame_times,
                              nlohmann::json({{"orbits_frame_ms", w->frame_ms}}).dump() + "\n");
      } catch (...) {
        std::fprintf(stderr, "wiresculpt-studio: %s\n",
                     describe_error(std::current_exception()).c_str());
        code = 2;
      }
    }
    if (options.script.empty() && options.screenshot.empty()) {
      while (!glfwWindowShouldClose(glfw)) w->frame();
    }
    w->worker.cancel();
    w->worker.wait_idle();
    g_window = nullptr;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(glfw);
  glfwTerminate();
  return code;
}

}  // namespace ws::studio
