// The reference of the large-input benchmark (docs/BENCHMARKS.md): CGAL's read_polygon_mesh of a
// model into a Surface_mesh, nothing else, so that `wiresculpt generate` on the same file can be
// timed against just reading it.   cgal_read_reference MODEL
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cstdio>

using Mesh = CGAL::Surface_mesh<CGAL::Simple_cartesian<double>::Point_3>;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MODEL\n", argv[0]);
    return 2;
  }
  Mesh mesh;
  if (!CGAL::IO::read_polygon_mesh(argv[1], mesh) || mesh.is_empty()) {
    std::fprintf(stderr, "%s: cannot read as a polygon mesh\n", argv[1]);
    return 2;
  }
  std::printf("%zu vertices, %zu faces\n", static_cast<std::size_t>(mesh.number_of_vertices()),
              static_cast<std::size_t>(mesh.number_of_faces()));
  return 0;
}
