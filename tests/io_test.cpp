// Mesh readers and writers: every format read from hand-written files, round trips through every
// writer, and every refusal with its message (file, line or byte offset).
#include "wiresculpt/mesh/io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "support/models.h"
#include "wiresculpt/core/error.h"

namespace ws {
namespace {

namespace fs = std::filesystem;

std::span<const std::byte> bytes_of(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

ReadResult read_string(const std::string& contents, MeshFormat format,
                       const ReadOptions& options = {}) {
  return read_mesh_from_memory(bytes_of(contents), format, "mem.test", options);
}

void write_bytes(const fs::path& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary);
  out << contents;
}

// Runs `fn`, which must throw InputError; checks that the message names `file` and that the
// error points at `line` / `byte` when given (0 = must have no line / no byte offset).
struct Expected {
  std::optional<std::uint64_t> line;
  std::optional<std::uint64_t> byte;
  std::string problem_contains;
};
void expect_input_error(const std::function<void()>& fn, const std::string& file, Expected e) {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_EQ(err.file(), file) << what;
    EXPECT_NE(what.find(file), std::string::npos) << what;
    // 0 stands for "no location of this kind".
    if (e.line) {
      if (*e.line == 0)
        EXPECT_FALSE(err.where().line) << what;
      else
        EXPECT_EQ(err.where().line, e.line) << what;
    }
    if (e.byte) {
      if (*e.byte == 0)
        EXPECT_FALSE(err.where().byte_offset) << what;
      else
        EXPECT_EQ(err.where().byte_offset, e.byte) << what;
    }
    if (!e.problem_contains.empty()) {
      EXPECT_NE(err.problem().find(e.problem_contains), std::string::npos) << what;
    }
  } catch (const std::exception& other) {
    ADD_FAILURE() << "wrong exception type: " << other.what();
  }
}

void expect_memory_error(const std::string& contents, MeshFormat format, Expected e,
                         const ReadOptions& options = {}) {
  expect_input_error([&] { read_string(contents, format, options); }, "mem.test", std::move(e));
}

// A closed octahedron with irrational-looking coordinates, so float formats lose precision.
TriMesh octahedron() {
  TriMesh m;
  m.V.resize(6, 3);
  m.V << 1.1, 0.1, 0.3, -0.9, 0.2, 0.1, 0.05, 1.3, -0.2, 0.1, -1.7, 0.2, 0.3, 0.1, 1.0 / 3.0, -0.2,
      0.15, -1.2345678901234567;
  m.F.resize(8, 3);
  m.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return m;
}

// Little-endian / big-endian binary values for hand-built files.
template <class T>
void put(std::string& out, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v =
        (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == in.size()) {
    const unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// ---------------------------------------------------------------- extension

TEST(MeshIo, FormatFromExtensionIsCaseInsensitive) {
  EXPECT_EQ(format_from_extension("a/b.OBJ"), MeshFormat::kObj);
  EXPECT_EQ(format_from_extension("x.Ply"), MeshFormat::kPly);
  EXPECT_EQ(format_from_extension("x.stl"), MeshFormat::kStl);
  EXPECT_EQ(format_from_extension("x.oFf"), MeshFormat::kOff);
  EXPECT_EQ(format_from_extension("x.gltf"), MeshFormat::kGltf);
  EXPECT_EQ(format_from_extension("x.GLB"), MeshFormat::kGlb);
  expect_input_error([] { format_from_extension("model.xyz"); }, "model.xyz", {0, 0, "extension"});
  expect_input_error([] { format_from_extension("model"); }, "model", {0, 0, "extension"});
  EXPECT_STREQ(format_name(MeshFormat::kGlb), "GLB");
}

// ---------------------------------------------------------------- OBJ

TEST(MeshIo, ObjPolygonsNegativeIndicesAndFileOrder) {
  const std::string obj =
      "# test\n"
      "mtllib missing.mtl\n"
      "o thing\n"
      "v 0 0 0\n"
      "v 1 0 0\n"
      "v 1 1 0\n"
      "v 0 1 0\n"
      "v 5 5 5\n"  // unreferenced, must stay vertex 4
      "vt 0 0\n"
      "vn 0 0 1\n"
      "usemtl red\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\n"  // quad
      "v 2 0 0\n"
      "v 2 1 0\n"
      "f -6 -2 -1 3\n"  // quad with relative indices: 2 6 7 3
      "f 1//1 3//1 4//1\n"
      "f 1 2\n";  // too short: skipped with a warning
  const ReadResult r = read_string(obj, MeshFormat::kObj);
  ASSERT_EQ(r.mesh.num_vertices(), 7);
  EXPECT_EQ(r.mesh.V.row(4), Eigen::RowVector3d(5, 5, 5));
  EXPECT_EQ(r.mesh.V.row(6), Eigen::RowVector3d(2, 1, 0));
  EXPECT_EQ(r.polygons_read, 3u);
  ASSERT_EQ(r.mesh.num_faces(), 5);
  const Eigen::RowVector3i expected[] = {{0, 1, 2}, {0, 2, 3}, {1, 5, 6}, {1, 6, 2}, {0, 2, 3}};
  for (int f = 0; f < 5; ++f) EXPECT_EQ(r.mesh.F.row(f), expected[f]) << "face " << f;
  EXPECT_EQ(r.format, MeshFormat::kObj);
  EXPECT_EQ(r.warnings.size(), 1u);
}

TEST(MeshIo, ObjPolygonWithMoreThan255Corners) {
  std::string obj;
  const int n = 300;
  for (int i = 0; i < n; ++i) {
    obj += "v " + std::to_string(std::cos(2 * M_PI * i / n)) + " " +
           std::to_string(std::sin(2 * M_PI * i / n)) + " 0\n";
  }
  obj += "f";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
  obj += "\n";
  const ReadResult r = read_string(obj, MeshFormat::kObj);
  EXPECT_EQ(r.polygons_read, 1u);
  ASSERT_EQ(r.mesh.num_faces(), n - 2);
  EXPECT_EQ(r.mesh.F.row(n - 3), Eigen::RowVector3i(0, n - 2, n - 1));
}

TEST(MeshIo, ObjRefusals) {
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", MeshFormat::kObj,
                      {4, {}, "out of range"});
  expect_memory_error("v 0 0 0\nv 1 0 0\nf 1 2 -3\nv 0 1 0\n", MeshFormat::kObj,
                      {3, {}, "out of range"});
  expect_memory_error("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::kObj,
                      {1, {}, "out of range"});
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", MeshFormat::kObj,
                      {4, {}, "face corner"});
  expect_memory_error("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::kObj, {2, {}, "NaN"});
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", MeshFormat::kObj, {3, {}, "NaN"});
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n", MeshFormat::kObj,
                      {3, {}, "infinite"});
  expect_memory_error("v 0 0 x\nf 1 1 1\n", MeshFormat::kObj, {1, {}, "coordinate"});
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 1 0\n", MeshFormat::kObj, {0, 0, "no faces"});
  expect_memory_error(std::string("\x7f\x45LF\x02\x01\x01\0\0\0", 10), MeshFormat::kObj,
                      {{}, 4, "does not look like OBJ"});
  expect_memory_error("hello world\nthis is text\n", MeshFormat::kObj,
                      {0, 0, "does not look like OBJ"});
  ReadOptions small;
  small.max_faces = 1;
  expect_memory_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n", MeshFormat::kObj,
                      {6, {}, "max_faces"}, small);
}

// ---------------------------------------------------------------- PLY

TEST(MeshIo, PlyAsciiWithExtraPropertiesAndElements) {
  const std::string ply =
      "ply\n"
      "format ascii 1.0\n"
      "comment hand-written\n"
      "element vertex 4\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property uchar red\n"
      "property list uchar float extra\n"
      "element material 1\n"
      "property list int int stuff\n"
      "element face 2\n"
      "property uchar flags\n"
      "property list uchar int vertex_index\n"
      "end_header\n"
      "0 0 0 255 2 0.5 0.5\n"
      "1 0 0 0 0\n"
      "1 1 0.5 9 1 7\n"
      "0 1 0 1 0\n"
      "3 1 2 3\n"
      "0 4 0 1 2 3\n"
      "1 3 0 2 1\n";
  const ReadResult r = read_string(ply, MeshFormat::kPly);
  ASSERT_EQ(r.mesh.num_vertices(), 4);
  EXPECT_EQ(r.mesh.V.row(2), Eigen::RowVector3d(1, 1, 0.5));
  EXPECT_EQ(r.polygons_read, 2u);
  ASSERT_EQ(r.mesh.num_faces(), 3);
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(r.mesh.F.row(2), Eigen::RowVector3i(0, 2, 1));
}

// A binary PLY of `m` with the given encoding, coordinate type and face list types, with a
// skipped element carrying a list in front of the faces.
std::string binary_ply(const TriMesh& m, bool big, bool doubles, bool uchar_count, bool int_index) {
  std::string h = "ply\nformat ";
  h += big ? "binary_big_endian 1.0\n" : "binary_little_endian 1.0\n";
  h += "element vertex " + std::to_string(m.V.rows()) + "\n";
  const char* t = doubles ? "double" : "float";
  h += std::string("property ") + t + " x\nproperty " + t + " y\nproperty " + t + " z\n";
  h += "property ushort quality\n";
  h += "element junk 2\nproperty list uchar short values\nproperty int tag\n";
  h += "element face " + std::to_string(m.F.rows()) + "\n";
  h += std::string("property list ") + (uchar_count ? "uchar " : "int ") +
       (int_index ? "int" : "uint16") + " vertex_indices\n";
  h += "end_header\n";
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (doubles)
        put<double>(h, m.V(i, k), big);
      else
        put<float>(h, float(m.V(i, k)), big);
    }
    put<std::uint16_t>(h, 7, big);
  }
  put<std::uint8_t>(h, 2);
  put<std::int16_t>(h, 1, big);
  put<std::int16_t>(h, 2, big);
  put<std::int32_t>(h, 3, big);
  put<std::uint8_t>(h, 0);
  put<std::int32_t>(h, 4, big);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    if (uchar_count)
      put<std::uint8_t>(h, 3);
    else
      put<std::int32_t>(h, 3, big);
    for (int k = 0; k < 3; ++k) {
      if (int_index)
        put<std::int32_t>(h, m.F(f, k), big);
      else
        put<std::uint16_t>(h, std::uint16_t(m.F(f, k)), big);
    }
  }
  return h;
}

TEST(MeshIo, PlyBinaryBothEndiannessesFloatAndDouble) {
  const TriMesh m = octahedron();
  for (bool big : {false, true}) {
    for (bool doubles : {false, true}) {
      for (bool uchar_count : {false, true}) {
        const bool int_index = uchar_count;
        SCOPED_TRACE(::testing::Message()
                     << "big=" << big << " double=" << doubles << " uchar_count=" << uchar_count);
        const ReadResult r =
            read_string(binary_ply(m, big, doubles, uchar_count, int_index), MeshFormat::kPly);
        ASSERT_EQ(r.mesh.num_vertices(), 6);
        ASSERT_EQ(r.mesh.num_faces(), 8);
        EXPECT_EQ(r.mesh.F, m.F);
        const double tol = doubles ? 0.0 : 1e-7;
        EXPECT_LE((r.mesh.V - m.V).cwiseAbs().maxCoeff(), tol);
      }
    }
  }
}

TEST(MeshIo, PlyTriangleStrips) {
  // Strip 0 1 2 3 then restart, 4 5 6 with a degenerate triangle (5 5 6 ...) in a second list.
  std::string h =
      "ply\nformat binary_little_endian 1.0\nelement vertex 7\nproperty float x\nproperty float "
      "y\nproperty float z\nelement tristrips 2\nproperty list int int "
      "vertex_indices\nend_header\n";
  for (int i = 0; i < 7; ++i) {
    put<float>(h, float(i % 2));
    put<float>(h, float(i / 2));
    put<float>(h, float(i > 3));
  }
  const std::vector<int> s0 = {0, 1, 2, 3, -1, 4, 5, 6};
  put<std::int32_t>(h, std::int32_t(s0.size()));
  for (int v : s0) put<std::int32_t>(h, v);
  const std::vector<int> s1 = {4, 4, 5, 6};  // (4,4,5) degenerate, then (5,4,6) reversed
  put<std::int32_t>(h, std::int32_t(s1.size()));
  for (int v : s1) put<std::int32_t>(h, v);
  const ReadResult r = read_string(h, MeshFormat::kPly);
  ASSERT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(2, 1, 3));  // odd triangle reversed
  EXPECT_EQ(r.mesh.F.row(2), Eigen::RowVector3i(4, 5, 6));  // restart resets the parity
  EXPECT_EQ(r.mesh.F.row(3), Eigen::RowVector3i(5, 4, 6));
  EXPECT_EQ(r.polygons_read, 4u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("degenerate"), std::string::npos);
}

TEST(MeshIo, PlyRefusals) {
  const TriMesh m = octahedron();
  const std::string good = binary_ply(m, false, false, true, true);
  const std::size_t header = good.find("end_header\n") + 11;
  // Truncated in the middle of the faces: the byte offset is the start of the cut face.
  const std::size_t face_bytes = 13, faces_start = good.size() - 8 * face_bytes;
  expect_memory_error(good.substr(0, faces_start + 3 * face_bytes + 5), MeshFormat::kPly,
                      {{}, faces_start + 3 * face_bytes + 1, "truncated"});
  // Truncated in the vertices: refused by the element size check at the element's start.
  expect_memory_error(good.substr(0, header + 20), MeshFormat::kPly, {{}, header, "truncated"});
  // A header claiming four billion faces must be refused without allocating.
  std::string huge =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 2000000000\n"
      "property list uchar int vertex_indices\nend_header\n";
  const std::size_t huge_faces = huge.size() + 36;
  huge += std::string(36 + 13, '\0');
  ReadOptions unlimited;
  unlimited.max_faces = std::size_t(1) << 40;
  expect_memory_error(huge, MeshFormat::kPly, {{}, huge_faces, "truncated"}, unlimited);
  expect_memory_error(huge, MeshFormat::kPly, {7, {}, "max_faces"});
  // Index out of range, ASCII (line) and binary (byte of the face).
  expect_memory_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
      MeshFormat::kPly, {13, {}, "out of range"});
  std::string bad_index = good;
  bad_index[bad_index.size() - 4] = 9;  // last index of the last face
  expect_memory_error(bad_index, MeshFormat::kPly, {{}, good.size() - face_bytes, "out of range"});
  expect_memory_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
      "end_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
      MeshFormat::kPly, {11, {}, "NaN"});
  expect_memory_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty flot y\n",
      MeshFormat::kPly, {5, {}, "bad PLY header"});
  expect_memory_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n",
                      MeshFormat::kPly, {0, 0, "end_header"});
  expect_memory_error("solid not a ply\n", MeshFormat::kPly, {0, 0, "does not look like PLY"});
  expect_memory_error(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
      MeshFormat::kPly, {0, 0, "no faces"});
}

// ---------------------------------------------------------------- STL

std::string binary_stl(const TriMesh& m, const std::string& header_start) {
  std::string h = header_start;
  h.resize(80, ' ');
  put<std::uint32_t>(h, std::uint32_t(m.F.rows()));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) put<float>(h, 0.f);
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) put<float>(h, float(m.V(m.F(f, c), k)));
    }
    put<std::uint16_t>(h, 0);
  }
  return h;
}

TEST(MeshIo, StlBinaryStartingWithSolidAndAscii) {
  const TriMesh m = octahedron();
  const ReadResult r =
      read_string(binary_stl(m, "solid looks like ascii but is binary"), MeshFormat::kStl);
  ASSERT_EQ(r.mesh.num_faces(), 8);
  // The 24 corners are the octahedron's 6 vertices: corners with the same bits are one vertex,
  // numbered in the order they first appear.
  ASSERT_EQ(r.mesh.num_vertices(), 6);
  std::vector<int> seen(6, -1);
  int next = 0;
  for (int f = 0; f < 8; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = r.mesh.F(f, c), original = m.F(f, c);
      if (seen[original] < 0) {
        EXPECT_EQ(v, next++);
        seen[original] = v;
      }
      EXPECT_EQ(v, seen[original]);
      EXPECT_LE((r.mesh.V.row(v) - m.V.row(original)).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
  const std::string ascii =
      "solid test\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n"
      "      vertex 0 1 0\n    endloop\n  endfacet\n"
      "  facet normal 0 0 1\n    outer loop\n      vertex 1 0 0\n      vertex 1 1 0\n"
      "      vertex 0 1 0\n    endloop\n  endfacet\n"
      "endsolid test\n";
  const ReadResult a = read_string(ascii, MeshFormat::kStl);
  EXPECT_EQ(a.mesh.num_faces(), 2);
  EXPECT_EQ(a.mesh.num_vertices(), 4);  // the shared corners (1 0 0) and (0 1 0) once each
  EXPECT_EQ(a.polygons_read, 2u);
  EXPECT_EQ(a.mesh.V.row(3), Eigen::RowVector3d(1, 1, 0));
  EXPECT_EQ(a.mesh.F.row(1), Eigen::RowVector3i(1, 3, 2));
}

TEST(MeshIo, StlRefusals) {
  const TriMesh m = octahedron();
  const std::string good = binary_stl(m, "solid tricky");
  expect_memory_error(good.substr(0, 84 + 50 * 3 + 20), MeshFormat::kStl,
                      {{}, 84 + 50 * 3, "truncated"});
  std::string huge = good.substr(0, 84);
  huge[80] = huge[81] = huge[82] = huge[83] = '\xff';
  expect_memory_error(huge, MeshFormat::kStl, {{}, 84, "truncated"});
  std::string nan = good;
  const float q = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan[84 + 50 * 2 + 12 + 4], &q, 4);
  expect_memory_error(nan, MeshFormat::kStl, {{}, 84 + 50 * 2, "NaN"});
  expect_memory_error(
      "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0\n",
      MeshFormat::kStl, {5, {}, ""});
  expect_memory_error(
      "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 inf\n"
      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid\n",
      MeshFormat::kStl, {5, {}, "NaN"});
  expect_memory_error("this is plain text and not an STL file\n", MeshFormat::kStl,
                      {0, 0, "does not look like STL"});
  expect_memory_error("solid empty\nendsolid empty\n", MeshFormat::kStl, {0, 0, "no faces"});
  std::string zero = good.substr(0, 84);
  zero[80] = zero[81] = zero[82] = zero[83] = '\0';
  expect_memory_error(zero, MeshFormat::kStl, {0, 0, "no faces"});
}

// ---------------------------------------------------------------- OFF

TEST(MeshIo, OffWithCommentsPolygonsAndColours) {
  const std::string off =
      "# leading comment\n"
      "OFF\n"
      "# counts follow\n"
      "5 2 0\n"
      "0 0 0\n"
      "1 0 0   # a comment after a vertex\n"
      "\n"
      "1 1 0\n"
      "0 1 0\n"
      "9 9 9\n"
      "4 0 1 2 3 255 0 0\n"  // quad with a colour
      "3 0 2 1\n";
  const ReadResult r = read_string(off, MeshFormat::kOff);
  ASSERT_EQ(r.mesh.num_vertices(), 5);
  EXPECT_EQ(r.polygons_read, 2u);
  ASSERT_EQ(r.mesh.num_faces(), 3);
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(r.mesh.F.row(2), Eigen::RowVector3i(0, 2, 1));
  // COFF: four colour values per vertex, counts on the header line.
  const ReadResult c = read_string(
      "COFF 3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2\n", MeshFormat::kOff);
  EXPECT_EQ(c.mesh.num_faces(), 1);
  EXPECT_EQ(c.mesh.V.row(2), Eigen::RowVector3d(0, 1, 0));
}

TEST(MeshIo, OffRefusals) {
  expect_memory_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", MeshFormat::kOff,
                      {6, {}, "out of range"});
  expect_memory_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", MeshFormat::kOff,
                      {5, {}, "NaN"});
  expect_memory_error("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", MeshFormat::kOff,
                      {6, {}, "end of file"});
  expect_memory_error("OFF\n4000000000 4000000000 0\n0 0 0\n", MeshFormat::kOff,
                      {2, {}, "end of file"});
  expect_memory_error("ply\n3 1 0\n", MeshFormat::kOff, {1, {}, "does not look like OFF"});
  expect_memory_error("# only a comment\n", MeshFormat::kOff, {0, 0, "does not look like OFF"});
  expect_memory_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::kOff, {0, 0, "no faces"});
  expect_memory_error("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", MeshFormat::kOff,
                      {6, {}, "indices"});
}

// ---------------------------------------------------------------- glTF / GLB

// Binary buffer: 4 float positions (a unit square) and 6 ushort indices (+ padding), then 3
// positions of a line primitive.
struct GltfParts {
  std::string buffer;
  std::string json_without_buffers;  // "buffers" is added by the caller
};

GltfParts gltf_parts() {
  GltfParts p;
  const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& v : pos) {
    for (float c : v) put<float>(p.buffer, c);
  }
  for (std::uint16_t i : {0, 1, 2, 0, 2, 3}) put<std::uint16_t>(p.buffer, i);  // 48..60
  // Interleaved strip of 4 vertices with a stride of 16 bytes (at 60).
  for (const auto& v : pos) {
    for (float c : v) put<float>(p.buffer, c);
    put<float>(p.buffer, 99.f);
  }
  p.json_without_buffers = R"(
  "asset": {"version": "2.0"},
  "scene": 1,
  "scenes": [{"nodes": [0]}, {"nodes": [1]}],
  "nodes": [
    {"mesh": 0},
    {"translation": [10, 0, 0], "children": [2, 3]},
    {"mesh": 0, "scale": [2, 2, 2]},
    {"mesh": 1, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]}
  ],
  "meshes": [
    {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1},
                    {"attributes": {"POSITION": 0}, "mode": 1}]},
    {"primitives": [{"attributes": {"POSITION": 2}, "mode": 5}]}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"},
    {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3"}
  ],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 48},
    {"buffer": 0, "byteOffset": 48, "byteLength": 12},
    {"buffer": 0, "byteOffset": 60, "byteLength": 64, "byteStride": 16}
  ])";
  return p;
}

void check_gltf_scene(const ReadResult& r) {
  // Scene 1: node 2 (square scaled by 2, translated by 10) then node 3 (strip translated by
  // (10, 0, 5)); the line primitive is skipped with a warning.
  ASSERT_EQ(r.mesh.num_vertices(), 8);
  ASSERT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.mesh.V.row(2), Eigen::RowVector3d(12, 2, 0));
  EXPECT_EQ(r.mesh.V.row(6), Eigen::RowVector3d(11, 1, 5));
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(r.mesh.F.row(2), Eigen::RowVector3i(4, 5, 6));
  EXPECT_EQ(r.mesh.F.row(3), Eigen::RowVector3i(5, 7, 6));  // odd strip triangle: v1 v3 v2
  EXPECT_EQ(r.polygons_read, 4u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("skipped"), std::string::npos);
}

TEST(MeshIo, GltfDataUriWithNodeTransforms) {
  const GltfParts p = gltf_parts();
  const std::string json = "{" + p.json_without_buffers + R"(, "buffers": [{"byteLength": )" +
                           std::to_string(p.buffer.size()) +
                           R"(, "uri": "data:application/octet-stream;base64,)" + base64(p.buffer) +
                           "\"}]}";
  std::vector<std::string> logged;
  Progress progress;
  progress.on_log = [&](LogLevel level, std::string_view msg) {
    if (level == LogLevel::kWarning) logged.emplace_back(msg);
  };
  const ReadResult r =
      read_mesh_from_memory(bytes_of(json), MeshFormat::kGltf, "scene.gltf", {}, progress);
  check_gltf_scene(r);
  EXPECT_EQ(logged.size(), r.warnings.size());
}

TEST(MeshIo, GltfExternalBufferAndGlb) {
  const GltfParts p = gltf_parts();
  const fs::path dir = test::temp_dir("io_gltf");
  write_bytes(dir / "data.bin", p.buffer);
  const std::string json = "{" + p.json_without_buffers + R"(, "buffers": [{"byteLength": )" +
                           std::to_string(p.buffer.size()) + R"(, "uri": "data.bin"}]})";
  write_bytes(dir / "scene.gltf", json);
  check_gltf_scene(read_mesh(dir / "scene.gltf"));
  // From memory external files are refused.
  expect_memory_error(json, MeshFormat::kGltf, {0, 0, "cannot load glTF"});

  // GLB: header, JSON chunk (padded with spaces), BIN chunk.
  std::string glb_json = "{" + p.json_without_buffers + R"(, "buffers": [{"byteLength": )" +
                         std::to_string(p.buffer.size()) + "}]}";
  while (glb_json.size() % 4 != 0) glb_json += ' ';
  std::string glb = "glTF";
  put<std::uint32_t>(glb, 2);
  put<std::uint32_t>(glb, std::uint32_t(12 + 8 + glb_json.size() + 8 + p.buffer.size()));
  put<std::uint32_t>(glb, std::uint32_t(glb_json.size()));
  put<std::uint32_t>(glb, 0x4E4F534Au);
  glb += glb_json;
  put<std::uint32_t>(glb, std::uint32_t(p.buffer.size()));
  put<std::uint32_t>(glb, 0x004E4942u);
  glb += p.buffer;
  write_bytes(dir / "scene.GLB", glb);
  const ReadResult r = read_mesh(dir / "scene.GLB");
  EXPECT_EQ(r.format, MeshFormat::kGlb);
  check_gltf_scene(r);

  expect_memory_error(glb.substr(0, glb.size() - 10), MeshFormat::kGlb,
                      {{}, glb.size() - 10, "truncated"});
  expect_memory_error(json, MeshFormat::kGlb, {0, 0, "does not look like GLB"});
  expect_memory_error(glb, MeshFormat::kGltf, {0, 0, "does not look like glTF"});
  expect_memory_error("{" + std::string(1000, '[') + std::string(1000, ']') + "}",
                      MeshFormat::kGltf, {{}, 64, "nested"});
  fs::remove_all(dir);
}

TEST(MeshIo, GltfFanMirroredNodeAndNoScenes) {
  // No scenes: every root node is read. Node 0 is a fan, node 1 the same fan mirrored in x,
  // whose triangles must be flipped to stay counter-clockwise. An image that cannot be loaded is
  // not needed.
  const GltfParts p = gltf_parts();
  const std::string json = R"({"asset": {"version": "2.0"},
    "nodes": [{"mesh": 0}, {"mesh": 0, "scale": [-1, 1, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 6}]}],
    "images": [{"uri": "missing.png"}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}],
    "buffers": [{"byteLength": )" +
                           std::to_string(p.buffer.size()) +
                           R"(, "uri": "data:application/octet-stream;base64,)" + base64(p.buffer) +
                           "\"}]}";
  const ReadResult r = read_string(json, MeshFormat::kGltf);
  ASSERT_EQ(r.mesh.num_vertices(), 8);
  ASSERT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(1, 2, 0));  // fan: (v1, v2, v0)
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(2, 3, 0));
  EXPECT_EQ(r.mesh.F.row(2), Eigen::RowVector3i(5, 4, 6));  // mirrored: flipped
  EXPECT_EQ(r.mesh.V.row(5), Eigen::RowVector3d(-1, 0, 0));
  const Eigen::MatrixX3d n = face_normals(r.mesh);
  for (int f = 0; f < 4; ++f) EXPECT_GT(n(f, 2), 0.99) << "face " << f;
}

TEST(MeshIo, GltfQuantizedPositionsAndByteIndices) {
  // Positions as normalised unsigned shorts with a padded stride of 8 bytes, indices as bytes.
  std::string buffer;
  const std::uint16_t pos[3][3] = {{0, 0, 0}, {65535, 0, 0}, {0, 65535, 32768}};
  for (const auto& v : pos) {
    for (std::uint16_t c : v) put<std::uint16_t>(buffer, c);
    put<std::uint16_t>(buffer, 0xffff);  // padding
  }
  for (std::uint8_t i : {0, 1, 2, 0}) put<std::uint8_t>(buffer, i);
  const std::string json = R"({"asset": {"version": "2.0"},
    "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "accessors": [
      {"bufferView": 0, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC3"},
      {"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 24, "byteStride": 8},
                    {"buffer": 0, "byteOffset": 24, "byteLength": 4}],
    "buffers": [{"byteLength": 28, "uri": "data:application/octet-stream;base64,)" +
                           base64(buffer) + "\"}]}";
  const ReadResult r = read_string(json, MeshFormat::kGltf);
  ASSERT_EQ(r.mesh.num_vertices(), 3);
  ASSERT_EQ(r.mesh.num_faces(), 1);
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.V.row(1), Eigen::RowVector3d(1, 0, 0));
  EXPECT_NEAR(r.mesh.V(2, 2), 32768.0 / 65535.0, 1e-15);
}

TEST(MeshIo, GltfRefusesIndicesOutOfRangeAndNoTriangles) {
  GltfParts p = gltf_parts();
  p.buffer[48] = 7;  // first index -> 7, beyond the 4 vertices
  const std::string json = "{" + p.json_without_buffers + R"(, "buffers": [{"byteLength": )" +
                           std::to_string(p.buffer.size()) +
                           R"(, "uri": "data:application/octet-stream;base64,)" + base64(p.buffer) +
                           "\"}]}";
  expect_memory_error(json, MeshFormat::kGltf, {0, 0, "out of range"});
  expect_memory_error(R"({"asset": {"version": "2.0"}})", MeshFormat::kGltf, {0, 0, "no faces"});
}

// ---------------------------------------------------------------- writers and round trips

TEST(MeshIo, RoundTripThroughEveryWriter) {
  const TriMesh m = octahedron();
  const fs::path dir = test::temp_dir("io_roundtrip");
  Eigen::MatrixX3d colors = Eigen::MatrixX3d::Constant(6, 3, 0.5);
  colors(0, 0) = 1.0;
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> write;
    double tol;  // 0: exact
    bool per_corner;
  };
  const std::vector<Case> cases = {
      {"a.obj", [&](const fs::path& f) { write_obj(f, m); }, 0.0, false},
      {"a.off", [&](const fs::path& f) { write_off(f, m); }, 0.0, false},
      {"a.ply", [&](const fs::path& f) { write_ply(f, m, true); }, 0.0, false},
      {"b.ply", [&](const fs::path& f) { write_ply(f, m, false); }, 0.0, false},
      {"c.ply", [&](const fs::path& f) { write_ply(f, m, true, colors); }, 0.0, false},
      {"d.ply", [&](const fs::path& f) { write_ply(f, m, false, colors); }, 0.0, false},
      {"a.stl", [&](const fs::path& f) { write_stl(f, m, true); }, 1e-7, true},
      {"b.stl", [&](const fs::path& f) { write_stl(f, m, false); }, 0.0, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path file = dir / c.name;
    c.write(file);
    const ReadResult r = read_mesh(file);
    ASSERT_EQ(r.mesh.num_faces(), m.num_faces());
    if (!c.per_corner) {
      EXPECT_EQ(r.mesh.F, m.F);
      ASSERT_EQ(r.mesh.num_vertices(), m.num_vertices());
      EXPECT_LE((r.mesh.V - m.V).cwiseAbs().maxCoeff(), c.tol);
    } else {
      for (int f = 0; f < m.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE((r.mesh.V.row(r.mesh.F(f, k)) - m.V.row(m.F(f, k))).cwiseAbs().maxCoeff(),
                    c.tol);
        }
      }
    }
    EXPECT_TRUE(r.warnings.empty());
  }
  // The binary STL header must not start with "solid" and the size matches 84 + 50 n.
  EXPECT_EQ(fs::file_size(dir / "a.stl"), 84u + 50u * 8u);
  // Only the written files remain: no temporary files.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, cases.size());
  fs::remove_all(dir);
}

TEST(MeshIo, PlyColoursAreWrittenAsBytes) {
  const TriMesh m = octahedron();
  Eigen::MatrixX3d colors = Eigen::MatrixX3d::Zero(6, 3);
  colors.row(1) << 1.0, 0.5, 2.0;  // 2.0 is clamped
  const fs::path dir = test::temp_dir("io_colors");
  write_ply(dir / "c.ply", m, false, colors);
  std::ifstream in(dir / "c.ply");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("property uchar red"), std::string::npos);
  EXPECT_NE(ss.str().find(" 255 128 255\n"), std::string::npos);
  EXPECT_THROW(write_ply(dir / "d.ply", m, true, Eigen::MatrixX3d::Zero(2, 3)), OptionError);
  fs::remove_all(dir);
}

TEST(MeshIo, AtomicWriteFailureNamesPathAndLeavesNothing) {
  const fs::path dir = test::temp_dir("io_atomic");
  const fs::path target = dir / "missing_folder" / "x.obj";
  try {
    write_obj(target, octahedron());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  // Renaming onto a directory fails after the temporary file was written: it must be removed.
  fs::create_directory(dir / "taken.obj");
  fs::create_directory(dir / "taken.obj" / "inside");
  EXPECT_THROW(write_obj(dir / "taken.obj", octahedron()), Error);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1u);
  write_file_atomically(dir / "plain.txt", "hello");
  EXPECT_EQ(fs::file_size(dir / "plain.txt"), 5u);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- file-level refusals

TEST(MeshIo, FileRefusals) {
  const fs::path dir = test::temp_dir("io_refuse");
  const std::string tri_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  auto refuse = [](const fs::path& p, Expected e) {
    expect_input_error([&] { read_mesh(p); }, p.string(), std::move(e));
  };
  refuse(dir / "missing.obj", {0, 0, "no such file"});
  if (fs::exists("/dev/null")) refuse("/dev/null", {0, 0, "not a regular file"});
  fs::create_directory(dir / "folder.obj");
  refuse(dir / "folder.obj", {0, 0, "directory"});
  write_bytes(dir / "empty.ply", "");
  refuse(dir / "empty.ply", {0, 0, "empty"});
  write_bytes(dir / "model.xyz", tri_obj);
  refuse(dir / "model.xyz", {0, 0, "extension"});
  write_bytes(dir / "wrong.ply", tri_obj);
  refuse(dir / "wrong.ply", {0, 0, "does not look like PLY"});
  write_bytes(dir / "wrong.glb", tri_obj);
  refuse(dir / "wrong.glb", {0, 0, "does not look like GLB"});
  write_bytes(dir / "wrong.off", tri_obj);
  refuse(dir / "wrong.off", {1, {}, "does not look like OFF"});
  write_bytes(dir / "garbage.obj", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  refuse(dir / "garbage.obj", {{}, 6, "does not look like OBJ"});
  write_bytes(dir / "points.obj", "v 0 0 0\nv 1 1 1\n");
  refuse(dir / "points.obj", {0, 0, "no faces"});
  write_bytes(dir / "locked.obj", tri_obj);
  fs::permissions(dir / "locked.obj", fs::perms::none);
  if (::geteuid() != 0) refuse(dir / "locked.obj", {0, 0, "cannot open"});
  fs::permissions(dir / "locked.obj", fs::perms::owner_all);
  write_bytes(dir / "ok.obj", tri_obj);
  EXPECT_EQ(read_mesh(dir / "ok.obj").mesh.num_faces(), 1);
  ReadOptions limit;
  limit.max_faces = 0;
  expect_input_error([&] { read_mesh(dir / "ok.obj", limit); }, (dir / "ok.obj").string(),
                     {4, {}, "max_faces"});
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- shared models

TEST(MeshIo, SharedModelsLoadWithTheirFileCounts) {
  const fs::path dir = test::shared_models_dir();
  if (dir.empty()) GTEST_SKIP() << "shared models not available";
  int models = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".obj") continue;
    SCOPED_TRACE(entry.path().filename().string());
    // Count the file's own v and f lines and the triangles its polygons make.
    std::ifstream in(entry.path());
    std::string line;
    int v = 0, f = 0, tris = 0;
    while (std::getline(in, line)) {
      if (line.rfind("v ", 0) == 0) ++v;
      if (line.rfind("f ", 0) == 0) {
        std::istringstream ss(line.substr(2));
        std::string tok;
        int corners = 0;
        while (ss >> tok) ++corners;
        ++f;
        tris += corners - 2;
      }
    }
    const ReadResult r = read_mesh(entry.path());
    EXPECT_EQ(r.mesh.num_vertices(), v);
    EXPECT_EQ(r.mesh.num_faces(), tris);
    EXPECT_EQ(r.polygons_read, std::size_t(f));
    ++models;
  }
  EXPECT_GE(models, 1);
}

}  // namespace
}  // namespace ws

namespace ws {
namespace {

// An L-shaped face listed from a corner that cannot see the whole polygon: a fan from it would
// put a triangle outside the L, flipped. Concave polygons are ear clipped instead.
TEST(MeshIoTriangulation, ConcavePolygonIsEarClipped) {
  const std::string obj =
      "v 3 1 0\nv 1 1 0\nv 1 2.5 0\nv 0 2.5 0\nv 0 0 0\nv 3 0 0\nf 1 2 3 4 5 6\n";
  const ReadResult r = read_mesh_from_memory(std::as_bytes(std::span(obj.data(), obj.size())),
                                             MeshFormat::kObj, "l.obj");
  ASSERT_EQ(r.mesh.num_faces(), 4);
  EXPECT_EQ(r.polygons_read, 1u);
  double area = 0.0;
  for (int f = 0; f < r.mesh.num_faces(); ++f) {
    const Vec3 a = r.mesh.vertex(r.mesh.F(f, 0)), b = r.mesh.vertex(r.mesh.F(f, 1)),
               c = r.mesh.vertex(r.mesh.F(f, 2));
    const double z = (b - a).cross(c - a).z();
    EXPECT_GT(z, 0.0) << "triangle " << f << " is flipped";
    area += 0.5 * z;
  }
  EXPECT_NEAR(area, 3.0 * 1.0 + 1.0 * 1.5, 1e-12);
}

TEST(MeshIoTriangulation, ConvexPolygonKeepsTheFan) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const ReadResult r = read_mesh_from_memory(std::as_bytes(std::span(obj.data(), obj.size())),
                                             MeshFormat::kObj, "q.obj");
  ASSERT_EQ(r.mesh.num_faces(), 2);
  EXPECT_EQ(r.mesh.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(r.mesh.F.row(1), Eigen::RowVector3i(0, 2, 3));
}

}  // namespace
}  // namespace ws
