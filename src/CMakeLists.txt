# The library, one folder per pipeline stage. CGAL is linked privately: its headers are
# included only by the few .cpp files that need it (repair, remeshing, closest points); so is
# cairo (export/templates_cairo.cpp only).
file(GLOB WS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wiresculpt/*/*.cpp)
add_library(wiresculpt STATIC ${WS_SOURCES})
target_include_directories(wiresculpt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(wiresculpt PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(wiresculpt
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE CGAL::CGAL TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
          PkgConfig::CAIRO)
if(WS_USE_CHOLMOD)
  target_link_libraries(wiresculpt PRIVATE ws_cholmod)
endif()
