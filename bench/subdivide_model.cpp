// Writes a model subdivided `levels` times (each triangle into four, positions unchanged) as OBJ,
// or as binary PLY or STL when OUT ends in .ply or .stl: the 200k-vertex input of the benchmarks
// is nefertiti subdivided once, made here rather than stored. With `noise`, every vertex is then
// moved by normally distributed noise of that many times the result's mean edge length per axis
// (a scan's noise; the same arguments give the same file).
//   subdivide_model IN OUT.{obj,ply,stl} [levels=1] [noise=0]
#include <cstdio>
#include <exception>
#include <string>

#include "wiresculpt/mesh/io.h"
#include "wiresculpt/mesh/repair.h"
#include "wiresculpt/mesh/shapes.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s IN OUT.{obj,ply,stl} [levels] [noise]\n", argv[0]);
    return 2;
  }
  try {
    ws::TriMesh m = ws::repair_mesh(ws::read_mesh(argv[1]).mesh, argv[1]).mesh;
    const int levels = argc > 3 ? std::stoi(argv[3]) : 1;
    for (int i = 0; i < levels; ++i) m = ws::shapes::subdivide_midpoint(m);
    const double noise = argc > 4 ? std::stod(argv[4]) : 0.0;
    if (noise > 0.0) m = ws::shapes::jittered(m, noise * ws::mean_edge_length(m));
    const std::string out = argv[2];
    const std::string ext = out.size() > 4 ? out.substr(out.size() - 4) : "";
    if (ext == ".ply") {
      ws::write_ply(out, m);
    } else if (ext == ".stl") {
      ws::write_stl(out, m);
    } else {
      ws::write_obj(out, m);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
