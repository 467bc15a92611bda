// The reference for the whole-process comparison with CGAL: CGAL's Heat_method_3 computing one
// geodesic field per source vertex and writing them as a CSV laid out like
// `wiresculpt geodesic --each` (vertex, d<V>...). Used by scripts/compare_cgal_heat.sh.
//
//   cgal_heat_reference MODEL OUT.csv V [V ...]
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <charconv>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using Kernel = CGAL::Simple_cartesian<double>;
using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
using Vertex = Mesh::Vertex_index;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s MODEL OUT.csv V [V ...]\n", argv[0]);
    return 2;
  }
  Mesh mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], mesh) || mesh.is_empty()) {
    std::fprintf(stderr, "%s: cannot read as a polygon mesh\n", argv[1]);
    return 2;
  }
  std::vector<Vertex> sources;
  for (int i = 3; i < argc; ++i) {
    const long v = std::stol(argv[i]);
    if (v < 0 || v >= static_cast<long>(mesh.number_of_vertices())) {
      std::fprintf(stderr, "source %ld out of range\n", v);
      return 2;
    }
    sources.push_back(Vertex(static_cast<Mesh::size_type>(v)));
  }
  auto dist = mesh.add_property_map<Vertex, double>("v:distance", 0.0).first;
  CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<Mesh> heat(mesh);

  const std::size_t n = mesh.number_of_vertices();
  std::vector<double> fields(n * sources.size());
  for (std::size_t k = 0; k < sources.size(); ++k) {
    heat.clear_sources();
    heat.add_source(sources[k]);
    heat.estimate_geodesic_distances(dist);
    for (Vertex v : mesh.vertices())
      fields[static_cast<std::size_t>(v) * sources.size() + k] = dist[v];
  }

  std::string out = "vertex";
  for (int i = 3; i < argc; ++i) out += std::string(",d") + argv[i];
  out += '\n';
  char buf[32];
  for (std::size_t v = 0; v < n; ++v) {
    out += std::to_string(v);
    for (std::size_t k = 0; k < sources.size(); ++k) {
      out += ',';
      const auto r = std::to_chars(buf, buf + sizeof buf, fields[v * sources.size() + k],
                                   std::chars_format::general, 9);
      out.append(buf, r.ptr);
    }
    out += '\n';
  }
  std::ofstream(argv[2], std::ios::binary) << out;
  return 0;
}
