// Reading and writing triangle meshes. The format is chosen by the file's extension and checked
// against its content; every malformed input is refused with an InputError naming the file, the
// line or byte offset where known, and the problem.
//
// Formats read: OBJ (one strict pass; polygons triangulated; materials and texture coordinates
// ignored; faces may name only vertices defined above them), PLY (ASCII, binary little- and
// big-endian; float or double coordinates; any integer list type; faces as polygon lists or as
// triangle strips), STL (ASCII and binary, told apart by content), OFF (also COFF/NOFF/STOFF),
// glTF and GLB (tinygltf; every triangle primitive of the default scene with node transforms
// applied; other primitive modes skipped with a warning; external buffers only via read_mesh).
//
// Vertices come in file order, unreferenced ones included, so vertex i of the result is vertex i
// of the file. Two exceptions: STL has no shared vertices, so its reader returns 3 vertices per
// triangle (repair welds them), and glTF appends the vertices of each primitive instance in
// scene order. Faces with fewer than 3 corners are skipped with a warning.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "wiresculpt/core/files.h"  // write_file_atomically, used by the writers below
#include "wiresculpt/core/progress.h"
#include "wiresculpt/mesh/tri_mesh.h"

namespace ws {

enum class MeshFormat { kObj, kPly, kStl, kOff, kGltf, kGlb };

// The format for a file name's extension (case-insensitive); throws InputError for an unknown one.
MeshFormat format_from_extension(const std::filesystem::path& path);
const char* format_name(MeshFormat format);

struct ReadOptions {
  // Refuse inputs with more triangles than this (after triangulating polygons).
  std::size_t max_faces = 20'000'000;
};

struct ReadResult {
  TriMesh mesh;  // as read: vertices in file order, polygons triangulated
  MeshFormat format = MeshFormat::kObj;
  std::size_t polygons_read = 0;      // faces as the file states them, before triangulation
                                      // (for PLY strips and glTF: the triangles they encode)
  std::vector<std::string> warnings;  // things skipped or ignored (also sent to Progress::warn)
};

// Reads a mesh file. Throws InputError for anything that cannot be used: missing or unreadable
// file, empty file, unknown extension or content that does not match it, truncated binary data,
// NaN or infinite coordinates, face indices out of range, more faces than options.max_faces.
ReadResult read_mesh(const std::filesystem::path& path, const ReadOptions& options = {},
                     const Progress& progress = {});

// Reads a mesh from memory; `name` is used in error messages (fuzzing and tests use this).
ReadResult read_mesh_from_memory(std::span<const std::byte> data, MeshFormat format,
                                 const std::string& name, const ReadOptions& options = {},
                                 const Progress& progress = {});

// Writers, used for round-trip tests and exports. Every writer writes to a temporary file beside
// `path` and renames it into place, so a failure never leaves a partial file.
// `vertex_colors`, when non-empty, is #V by 3 in [0, 1] (PLY only).
void write_obj(const std::filesystem::path& path, const TriMesh& mesh);
void write_off(const std::filesystem::path& path, const TriMesh& mesh);
void write_stl(const std::filesystem::path& path, const TriMesh& mesh, bool binary = true);
void write_ply(const std::filesystem::path& path, const TriMesh& mesh, bool binary = true,
               const Eigen::MatrixX3d& vertex_colors = {});

}  // namespace ws
