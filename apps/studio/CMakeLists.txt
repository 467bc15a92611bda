# WireSculpt Studio (docs/studio.md): the action layer (no window, always built, tested without a
# display) and the window over it (Dear ImGui, GLFW 3.3, OpenGL 3.3 core), built when Debian's
# libimgui-dev, libglfw3-dev and libgl-dev are installed (scripts/install-deps.sh adds them).
add_library(ws_studio_actions STATIC actions.cpp)
target_include_directories(ws_studio_actions PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(ws_studio_actions PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(ws_studio_actions PUBLIC wiresculpt nlohmann_json::nlohmann_json)

# Debian's libimgui-dev is a static libimgui.a with the GLFW and OpenGL 3 backends compiled in
# (headers in /usr/include/imgui/backends); its pkg-config file pulls in libstb.
pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
pkg_check_modules(GLFW QUIET IMPORTED_TARGET glfw3>=3.3)
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET)
find_path(WS_STB_IMAGE_WRITE stb_image_write.h PATH_SUFFIXES stb)

set(missing "")
if(NOT IMGUI_FOUND)
  list(APPEND missing "libimgui-dev")
endif()
if(NOT GLFW_FOUND)
  list(APPEND missing "libglfw3-dev")
endif()
if(NOT OpenGL_FOUND)
  list(APPEND missing "libgl-dev")
endif()
if(NOT WS_STB_IMAGE_WRITE)
  list(APPEND missing "libstb-dev")
endif()

if(missing)
  list(JOIN missing ", " missing_text)
  message(STATUS "WireSculpt Studio will not be built: missing ${missing_text} "
                 "(scripts/install-deps.sh installs them); the rest builds as usual")
  set(WS_STUDIO_BUILT OFF CACHE INTERNAL "")
else()
  add_executable(wiresculpt_studio main.cpp app.cpp render.cpp)
  set_target_properties(wiresculpt_studio PROPERTIES OUTPUT_NAME wiresculpt-studio)
  target_compile_options(wiresculpt_studio PRIVATE -Wall -Wextra)
  target_include_directories(wiresculpt_studio SYSTEM PRIVATE ${WS_STB_IMAGE_WRITE})
  target_link_libraries(wiresculpt_studio PRIVATE ws_studio_actions PkgConfig::IMGUI
                        PkgConfig::GLFW OpenGL::GL ${CMAKE_DL_LIBS})
  set(WS_STUDIO_BUILT ON CACHE INTERNAL "")
  message(STATUS "WireSculpt Studio: build/bin/wiresculpt-studio")
endif()
