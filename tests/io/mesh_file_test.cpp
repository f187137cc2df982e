// Mesh files: STL (binary, ASCII) and OBJ written and read back to the same vertices and
// triangles, hand-written files read as their text says, every refusal with its message, and
// no byte sequence that does anything but read or refuse.

#include "io/mesh_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "io/scene_json.hpp"
#include "mesh_support.hpp"
#include "test_support.hpp"

namespace sphbim::test {
namespace {

using io::MeshFileLimits;
using io::read_mesh_file;

/// `mesh` with every coordinate rounded to single precision, as binary STL stores it. Through a
/// volatile float: GCC 12.2 at -O3 vectorizes the plain loop and leaves the x and y of the last
/// two vertices of 162 unrounded (reproduced with std::array<double, 3> alone, without Eigen).
MeshSpec in_single_precision(MeshSpec mesh) {
  for (Vec3& p : mesh.vertices)
    for (int k = 0; k < 3; ++k) {
      volatile float rounded = static_cast<float>(p[k]);
      p[k] = static_cast<double>(rounded);
    }
  return mesh;
}

class MeshFile : public ::testing::Test {
 protected:
  template <class Write>
  std::string written(const std::string& name, const MeshSpec& mesh, Write write) const {
    const std::string path = dir_.file(name);
    std::ofstream out(path, std::ios::binary);
    write(mesh, out);
    out.close();
    return path;
  }
  std::string refusal(const std::string& path, const MeshFileLimits& limits = {}) const {
    const io::InputError e = error_of([&] { read_mesh_file(path, limits); });
    EXPECT_EQ(e.key(), "wall.file");
    return e.what();
  }
  TempDir dir_;
};

const MeshSpec kBox = box_mesh(Vec3(-1, -2, -3), Vec3(1.5, 2, 3.25), FluidSide::inside);
const MeshSpec kSphere = sphere_mesh(0.7, 2, FluidSide::inside);

TEST_F(MeshFile, BinaryStlRoundTripsInSinglePrecision) {
  // The box's corners are floats: exact. The sphere's round to floats, and still merge.
  const MeshSpec box = read_mesh_file(written("box.stl", kBox, io::write_stl));
  EXPECT_EQ(box, in_first_appearance_order(kBox));
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  const MeshSpec sphere = read_mesh_file(written("sphere.stl", kSphere, io::write_stl));
  EXPECT_EQ(sphere, in_first_appearance_order(in_single_precision(kSphere)));
  EXPECT_EQ(sphere.vertices.size(), 162u);
  EXPECT_EQ(sphere.triangles.size(), 320u);
  EXPECT_EQ(std::filesystem::file_size(dir_.file("sphere.stl")), 84u + 50u * 320u);
}

TEST_F(MeshFile, AsciiStlRoundTripsExactly) {
  EXPECT_EQ(read_mesh_file(written("box.stl", kBox, io::write_stl_ascii)),
            in_first_appearance_order(kBox));
  const MeshSpec sphere = read_mesh_file(written("sphere.stl", kSphere, io::write_stl_ascii));
  EXPECT_EQ(sphere, in_first_appearance_order(kSphere));
  EXPECT_NE(sphere, in_first_appearance_order(in_single_precision(kSphere)));  // doubles kept
}

TEST_F(MeshFile, ObjRoundTripsExactlyInFileOrder) {
  EXPECT_EQ(read_mesh_file(written("box.obj", kBox, io::write_obj)), kBox);
  EXPECT_EQ(read_mesh_file(written("sphere.obj", kSphere, io::write_obj)), kSphere);
  // The fluid is not in the file: it reads back as the default.
  const MeshSpec outside = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), FluidSide::outside);
  MeshSpec read = read_mesh_file(written("outside.obj", outside, io::write_obj));
  EXPECT_EQ(read.fluid, FluidSide::inside);
  read.fluid = FluidSide::outside;
  EXPECT_EQ(read, outside);
}

TEST_F(MeshFile, BinaryStlIsToldBySizeEvenWhenItsHeaderSaysSolid) {
  const std::string path = written("solid.stl", kBox, io::write_stl);
  {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.write("solid box", 9);
  }
  EXPECT_EQ(read_mesh_file(path), in_first_appearance_order(kBox));
}

TEST_F(MeshFile, HandWrittenAsciiStlTetrahedron) {
  // Keywords in any case, blank lines, CRLF, a second solid, signed numbers.
  const auto path =
      dir_.write("tet.STL",
                 "solid tet\r\n"
                 "facet normal 0 0 -1\n outer loop\n"
                 "  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n endloop\nendfacet\n"
                 "\n"
                 "FACET NORMAL 0 -1 0\n OUTER LOOP\n"
                 "  VERTEX +0 0 0\n  VERTEX 1 0 0\n  VERTEX 0 0 1e0\n ENDLOOP\nENDFACET\n"
                 "endsolid tet\n"
                 "solid more\n"
                 "facet normal -1 0 0\nouter loop\n"
                 "vertex 0 0 0\nvertex 0 0 1\nvertex 0 1 0\nendloop\nendfacet\n"
                 "facet normal 1 1 1\nouter loop\n"
                 "vertex 1 0 0\nvertex 0 1 0\nvertex -0 0 1\nendloop\nendfacet\n"
                 "endsolid more");
  const MeshSpec tet = read_mesh_file(path.string());
  const std::vector<Vec3> vertices = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {2, 1, 3}};
  EXPECT_EQ(tet.vertices, vertices);  // -0 merged with +0
  EXPECT_EQ(tet.triangles, triangles);
  EXPECT_EQ(tet.fluid, FluidSide::inside);
}

TEST_F(MeshFile, ObjPolygonsAreFannedAndEveryIndexFormIsRead) {
  const auto path = dir_.write("quad.obj",
                               "# a unit square and a pentagon\n"
                               "mtllib x.mtl\no square\ng group\ns off\nusemtl m\n"
                               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0 1\n"
                               "vt 0 0\nvn 0 0 1\nvp 0.5\n"
                               "f 1 2 3 4  # fanned about vertex 1\n"
                               "v 2 0 0 0.5 0.5 0.5\nv 3 0 0\nv 3 1 0\n"
                               "f -3/1/1 -2//1 \\\n -1/1 3 2/1/1\n"
                               "f 5 6 7\n");
  const MeshSpec mesh = read_mesh_file(path.string());
  ASSERT_EQ(mesh.vertices.size(), 7u);
  EXPECT_EQ(mesh.vertices[3], Vec3(0, 1, 0));
  EXPECT_EQ(mesh.vertices[4], Vec3(2, 0, 0));
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6},
                                                     {4, 6, 2}, {4, 2, 1}, {4, 5, 6}};
  EXPECT_EQ(mesh.triangles, triangles);
}

TEST_F(MeshFile, ObjMayNameALaterVertex) {
  const auto path = dir_.write("later.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}};
  EXPECT_EQ(read_mesh_file(path.string()).triangles, triangles);
}

TEST_F(MeshFile, RefusesMissingUnreadableAndUnknownFiles) {
  const std::string missing = dir_.file("missing.stl");
  EXPECT_EQ(refusal(missing), "wall.file: " + missing + ": does not exist");
  std::filesystem::create_directory(dir_.path() / "folder.obj");
  EXPECT_EQ(refusal(dir_.file("folder.obj")),
            "wall.file: " + dir_.file("folder.obj") + ": is not a regular file");
  const auto ply = dir_.write("mesh.ply", "ply\n");
  EXPECT_EQ(refusal(ply.string()), "wall.file: " + ply.string() +
                                       ": unknown extension \".ply\" (sphbim reads .stl and .obj)");
  const auto none = dir_.write("mesh", "");
  EXPECT_EQ(refusal(none.string()), "wall.file: " + none.string() +
                                        ": unknown extension \"\" (sphbim reads .stl and .obj)");
}

TEST_F(MeshFile, RefusesTruncatedOrForeignStl) {
  const std::string path = written("cut.stl", kBox, io::write_stl);
  std::filesystem::resize_file(path, 84 + 50 * 12 - 10);
  EXPECT_EQ(refusal(path), "wall.file: " + path +
                               ": is not a whole binary STL file: its header counts 12 triangles, "
                               "which take 84 + 50 * 12 = 684 bytes, but the file has 674 "
                               "(truncated, or not STL)");
  const auto tiny = dir_.write("tiny.stl", "PK\x03\x04");
  EXPECT_EQ(refusal(tiny.string()), "wall.file: " + tiny.string() +
                                        ": is neither binary STL (4 bytes, fewer than its 84-byte "
                                        "header) nor ASCII STL (it does not begin with \"solid\")");
  const auto empty = dir_.write("empty.stl", std::string(84, '\0'));
  EXPECT_EQ(refusal(empty.string()),
            "wall.file: " + empty.string() + ": has no triangles (its binary STL header counts 0)");
}

TEST_F(MeshFile, RefusesNonFiniteBinaryCoordinates) {
  const std::string path = written("nan.stl", kBox, io::write_stl);
  {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(84 + 50 + 12 + 4);  // triangle 1, corner 0, y
    const unsigned char nan[4] = {0x00, 0x00, 0xc0, 0x7f};
    f.write(reinterpret_cast<const char*>(nan), 4);
  }
  EXPECT_EQ(refusal(path), "wall.file: " + path + ": triangle 1 has a non-finite coordinate");
}

TEST_F(MeshFile, RefusesAsciiStlThatDoesNotParseNamingTheLine) {
  const std::string head = "solid t\nfacet normal 0 0 1\nouter loop\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "vertex 0 0\n", "line 4: expected \"vertex x y z\", found \"vertex 0 0\""},
      {head + "vertex 0 0 zero\n", "line 4: \"zero\" is not a finite number"},
      {head + "vertex 0 0 1e999\n", "line 4: \"1e999\" is not a finite number"},
      {head + "vertex 0 0 nan\n", "line 4: \"nan\" is not a finite number"},
      {head + "vertex 0 0 0\nvertex 1 0 0\nendloop\n",
       "line 6: a facet needs 3 vertices, this one has 2"},
      {head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n",
       "line 7: a facet has 3 vertices, this one has more"},
      {head + "vertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n",
       "line 8: the file ends before \"facet normal nx ny nz\" or \"endsolid NAME\""},
      {"solid t\nfacet 0 0 1\n",
       "line 2: expected \"facet normal nx ny nz\" or \"endsolid NAME\", found \"facet 0 0 1\""},
      {"solid t\nendsolid t\njunk\n", "line 3: expected \"solid NAME\", found \"junk\""},
  };
  for (const auto& [text, message] : cases) {
    const auto path = dir_.write("bad.stl", text);
    EXPECT_EQ(refusal(path.string()), "wall.file: " + path.string() + " " + message) << text;
  }
  const auto empty = dir_.write("none.stl", "solid empty\nendsolid empty\n");
  EXPECT_EQ(refusal(empty.string()),
            "wall.file: " + empty.string() + ": has no triangles (no facet)");
}

TEST_F(MeshFile, RefusesBadObjLinesNamingTheLine) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "v 1 2\n",
       "line 4: expected \"v x y z\" (with an optional w, or r g b), found 2 "
       "numbers"},
      {head + "v 1 2 x\n", "line 4: \"x\" is not a finite number"},
      {head + "f 1 2\n", "line 4: a face needs at least 3 vertices, this one has 2"},
      {head + "f 1 2 three\n",
       "line 4: bad face vertex \"three\" (expected v, v/vt, v//vn or v/vt/vn)"},
      {head + "f 1 2 3/\n", "line 4: bad face vertex \"3/\" (expected v, v/vt, v//vn or v/vt/vn)"},
      {head + "f 1 2 3/1/1/1\n",
       "line 4: bad face vertex \"3/1/1/1\" (expected v, v/vt, v//vn or v/vt/vn)"},
      {head + "f 1 2 0\n", "line 4: vertex index 0 is out of range (OBJ counts vertices from 1)"},
      {head + "f -1 -2 -4\n", "line 4: vertex index -4 is out of range (3 vertices so far)"},
      {head + "f 1 2 4\nf 1 2 9\nf 2 3 5\n",
       "line 5: vertex index 9 is out of range (the file has 3 vertices)"},
      {head + "f 1 2 99999999999999999999\n",
       "line 4: bad face vertex \"99999999999999999999\" (expected v, v/vt, v//vn or v/vt/vn)"},
      {head + "f 1 2 40000000\n",
       "line 4: vertex index 40000000 is out of range (above the limit of 30000000 vertices)"},
      {head + "l 1 2\n",
       "line 4: unsupported statement \"l\" (sphbim reads v and f, and ignores "
       "vt, vn, vp, g, o, s, usemtl and mtllib)"},
  };
  for (const auto& [text, message] : cases) {
    const auto path = dir_.write("bad.obj", text);
    EXPECT_EQ(refusal(path.string()), "wall.file: " + path.string() + " " + message) << text;
  }
  const auto empty = dir_.write("none.obj", head + "# no faces\n");
  EXPECT_EQ(refusal(empty.string()),
            "wall.file: " + empty.string() + ": has no triangles (no f line)");
}

TEST_F(MeshFile, RefusesFilesAboveTheLimitsBeforeReadingThem) {
  const MeshFileLimits defaults;
  EXPECT_EQ(defaults.max_bytes, std::uintmax_t{1} << 30);
  EXPECT_EQ(defaults.max_triangles, 10'000'000u);
  MeshFileLimits small;
  small.max_triangles = 5;
  const std::string binary = written("box.stl", kBox, io::write_stl);
  EXPECT_EQ(refusal(binary, small),
            "wall.file: " + binary + ": has 12 triangles, above the limit of 5");
  const std::string ascii = written("ascii.stl", kBox, io::write_stl_ascii);
  EXPECT_EQ(refusal(ascii, small), "wall.file: " + ascii + " line 42: more than 5 triangles");
  const std::string obj = written("box.obj", kBox, io::write_obj);
  EXPECT_EQ(refusal(obj, small), "wall.file: " + obj + " line 15: more than 5 triangles");
  small.max_triangles = 2;  // at most 6 vertices
  EXPECT_EQ(refusal(obj, small), "wall.file: " + obj + " line 8: more than 6 vertices");
  MeshFileLimits tight;
  tight.max_bytes = 683;
  EXPECT_EQ(refusal(binary, tight),
            "wall.file: " + binary + ": is 684 bytes, above the limit of 683");
  tight.max_bytes = 684;
  EXPECT_EQ(read_mesh_file(binary, tight).triangles.size(), 12u);
}

TEST_F(MeshFile, RefusesAbsurdlyLongLines) {
  const auto path = dir_.write("long.obj", "v 0 0 " + std::string(2 << 20, '0') + "\n");
  EXPECT_EQ(refusal(path.string()),
            "wall.file: " + path.string() + " line 1: longer than 1048576 bytes");
}

TEST_F(MeshFile, NoByteSequenceDoesMoreThanReadOrRefuse) {
  // Valid files with bytes overwritten, cut short, and random bytes: each reads to a mesh whose
  // indices are in range, or is refused with an InputError (never a crash or another exception).
  std::ostringstream binary, ascii, obj;
  io::write_stl(kSphere, binary);
  io::write_stl_ascii(kBox, ascii);
  io::write_obj(kBox, obj);
  const std::vector<std::pair<std::string, std::string>> seeds = {
      {"m.stl", binary.str()}, {"m.stl", ascii.str()}, {"m.obj", obj.str()}};
  std::mt19937 random(20261218);
  int read = 0, refused = 0;
  for (int round = 0; round < 600; ++round) {
    const auto& [name, seed] = seeds[static_cast<std::size_t>(round) % seeds.size()];
    std::string text = seed;
    const int flips = 1 + static_cast<int>(random() % 8);
    for (int i = 0; i < flips; ++i)
      text[random() % text.size()] = static_cast<char>(random() % 256);
    if (round % 5 == 0) text.resize(random() % text.size());
    if (round % 7 == 0) {
      text.resize(random() % 300);
      for (char& c : text) c = static_cast<char>(random() % 256);
    }
    const auto path = dir_.write(name, text);
    try {
      const MeshSpec mesh = read_mesh_file(path.string());
      for (const auto& t : mesh.triangles)
        for (const int v : t)
          ASSERT_TRUE(v >= 0 && static_cast<std::size_t>(v) < mesh.vertices.size()) << round;
      ++read;
    } catch (const io::InputError&) {
      ++refused;
    }
  }
  EXPECT_GT(read, 0);
  EXPECT_GT(refused, 0);
}

TEST(MeshWrite, BinaryStlRefusesCoordinatesBeyondSinglePrecision) {
  const MeshSpec far = box_mesh(Vec3(0, 0, 0), Vec3(1e39, 1, 1), FluidSide::inside);
  std::ostringstream out;
  EXPECT_THROW(io::write_stl(far, out), std::range_error);
}

// A scene's "wall": {"type": "mesh", "file": PATH} reads the file, takes "fluid" beside it, and
// is written back as the mesh it read; a missing file is refused under wall.file.
TEST_F(MeshFile, ASceneWallNamesItsFile) {
  const std::string path = written("box.obj", kBox, io::write_obj);
  const io::Json text = {{"dimension", 3},
                         {"wall", {{"type", "mesh"}, {"file", path}, {"fluid", "outside"}}},
                         {"probes", {{"points", {{2, 0, 0}}}}}};
  const Scene s = io::scene_from_json(text);
  MeshSpec expected = kBox;
  expected.fluid = FluidSide::outside;
  EXPECT_EQ(std::get<MeshSpec>(s.wall), expected);
  EXPECT_EQ(io::scene_to_json(s).at("wall"), io::mesh_wall_json(expected));
  io::Json missing = text;
  missing["wall"]["file"] = dir_.file("absent.stl");
  const io::InputError e = error_of([&] { io::scene_from_json(missing); });
  EXPECT_EQ(e.key(), "wall.file");
  EXPECT_NE(std::string(e.what()).find("absent.stl"), std::string::npos) << e.what();
  io::Json both = text;
  both["wall"]["vertices"] = io::Json::array();
  EXPECT_EQ(error_of([&] { io::scene_from_json(both); }).key(), "wall.file");
  const io::Json plane = {{"wall", {{"file", path}}}};
  EXPECT_EQ(error_of([&] { io::scene_from_json(plane); }).key(), "wall.file");
}

TEST(MeshWallJson, IsTheSceneWallWithExactNumbers) {
  const MeshSpec box = box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3), FluidSide::outside);
  const io::Json j = io::mesh_wall_json(box);
  EXPECT_EQ(j.at("type"), "mesh");
  EXPECT_EQ(j.at("fluid"), "outside");
  ASSERT_EQ(j.at("vertices").size(), 8u);
  ASSERT_EQ(j.at("triangles").size(), 12u);
  EXPECT_EQ(j.at("vertices")[7], io::Json({1.0, 2.0, 3.0}));
  EXPECT_EQ(j.size(), 4u);
  // Dumped and parsed, every coordinate is the same double.
  const io::Json back = io::parse_json_text(io::mesh_wall_json(kSphere).dump());
  EXPECT_EQ(back.at("fluid"), "inside");
  for (std::size_t i = 0; i < kSphere.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(back.at("vertices")[i][static_cast<std::size_t>(k)].get<double>(),
                kSphere.vertices[i][k]);
  for (std::size_t i = 0; i < kSphere.triangles.size(); ++i)
    EXPECT_EQ(back.at("triangles")[i].get<std::vector<int>>(),
              std::vector<int>(kSphere.triangles[i].begin(), kSphere.triangles[i].end()));
}

}  // namespace
}  // namespace sphbim::test
