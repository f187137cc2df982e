// `sphbim mesh`, run as a user would: each solid's wall JSON has the generator's counts and
// exact numbers and is closed and outward; --out writes STL and OBJ that read back to the same
// mesh; every bad option exits 2 naming it and leaves no file.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <map>
#include <utility>

#include "io/json_input.hpp"
#include "io/mesh_file.hpp"
#include "mesh_support.hpp"
#include "test_support.hpp"

namespace sphbim::test {
namespace {

using io::Json;

struct MeshRun {
  int status = -1;
  std::string out, err;
};

MeshRun run_sphbim(const TempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = std::string("'") + SPHBIM_BINARY + "' " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_file(out), read_file(err)};
}

MeshSpec mesh_of(const Json& wall) {
  MeshSpec mesh;
  for (const Json& v : wall.at("vertices"))
    mesh.vertices.emplace_back(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
  for (const Json& t : wall.at("triangles"))
    mesh.triangles.push_back({t.at(0).get<int>(), t.at(1).get<int>(), t.at(2).get<int>()});
  mesh.fluid = wall.at("fluid") == "outside" ? FluidSide::outside : FluidSide::inside;
  return mesh;
}

/// Every edge is used twice, once in each direction: closed and consistently oriented.
::testing::AssertionResult closed(const MeshSpec& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles)
    for (std::size_t c = 0; c < 3; ++c) ++directed[{t[c], t[(c + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1)
      return ::testing::AssertionFailure()
             << "edge " << edge.first << "-" << edge.second << " used " << count
             << " times, its reverse " << (reverse == directed.end() ? 0 : reverse->second)
             << " times";
  }
  return ::testing::AssertionSuccess();
}

/// The enclosed volume by the divergence theorem: positive when the triangles face outward.
double volume(const MeshSpec& mesh) {
  double six_v = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    six_v += a.x() * (b.y() * c.z() - b.z() * c.y()) - a.y() * (b.x() * c.z() - b.z() * c.x()) +
             a.z() * (b.x() * c.y() - b.y() * c.x());
  }
  return six_v / 6;
}

class MeshCli : public ::testing::Test {
 protected:
  /// The wall JSON `sphbim mesh ARGS` prints, after checking its status and summary line.
  Json wall(const std::string& args) {
    const MeshRun run = run_sphbim(dir_, "mesh " + args);
    EXPECT_EQ(run.status, 0) << run.err;
    if (run.status != 0) return Json::object();
    const Json j = io::parse_json_text(run.out);
    EXPECT_EQ(run.err, "sphbim: mesh: " + std::to_string(j.at("vertices").size()) + " vertices, " +
                           std::to_string(j.at("triangles").size()) + " triangles\n");
    return j;
  }
  std::string quoted(const std::string& name) const { return "'" + dir_.file(name) + "'"; }
  TempDir dir_;
};

TEST_F(MeshCli, EachSolidHasItsCountsAndIsClosedAndOutward) {
  struct Case {
    std::string args;
    std::size_t vertices, triangles;
    double volume;
  };
  const std::vector<Case> cases = {
      {"box --lo 0,0,0 --hi 1,2,3", 8, 12, 6},
      {"box --lo -1 -1 -1 --hi 1 1 1", 8, 12, 8},
      {"prism --polygon 0,0,2,0,2,1,1,1,1,2,0,2 --z0 -1 --z1 1", 12, 20, 6},  // an L
      {"cylinder --radius 1 --height 2 --segments 16", 34, 64, 16 * std::sin(2 * kPi / 16)},
      {"sphere --radius 1 --subdivisions 0", 12, 20, -1},
      {"sphere --radius 1 --subdivisions 2", 162, 320, -1},
  };
  for (const Case& c : cases) {
    const Json j = wall(c.args);
    ASSERT_EQ(j.size(), 4u) << c.args;
    EXPECT_EQ(j.at("type"), "mesh");
    EXPECT_EQ(j.at("fluid"), "inside");
    const MeshSpec mesh = mesh_of(j);
    EXPECT_EQ(mesh.vertices.size(), c.vertices) << c.args;
    EXPECT_EQ(mesh.triangles.size(), c.triangles) << c.args;
    EXPECT_TRUE(closed(mesh)) << c.args;
    if (c.volume > 0) {
      EXPECT_TRUE(near(volume(mesh), c.volume, 0, 1e-14)) << c.args;
    }
    EXPECT_GT(volume(mesh), 0) << c.args;
  }
}

TEST_F(MeshCli, TheJsonHoldsTheGeneratorsDoublesExactly) {
  EXPECT_EQ(mesh_of(wall("sphere --radius 0.7 --subdivisions 3")),
            sphere_mesh(0.7, 3, FluidSide::inside));
  EXPECT_EQ(mesh_of(wall("cylinder --radius 0.3 --height 1.1 --segments 7 --fluid outside")),
            cylinder_mesh(0.3, 1.1, 7, FluidSide::outside));
  const std::vector<Vec2> square = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  EXPECT_EQ(mesh_of(wall("prism --polygon 0,0,1,0,1,1,0,1 --z0 0.1 --z1 0.2")),
            prism_mesh(square, 0.1, 0.2, FluidSide::inside));
}

TEST_F(MeshCli, OutWritesJsonStlAndObjThatReadBack) {
  const std::string args = "mesh sphere --radius 1 --subdivisions 2 --fluid outside --out ";
  const MeshSpec expected = sphere_mesh(1, 2, FluidSide::outside);
  for (const std::string name : {"s.json", "s.stl", "s.obj"}) {
    const MeshRun run = run_sphbim(dir_, args + quoted(name));
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_TRUE(run.out.empty());
    EXPECT_EQ(run.err,
              "sphbim: mesh: 162 vertices, 320 triangles, written to " + dir_.file(name) + "\n");
  }
  EXPECT_EQ(mesh_of(io::parse_json_text(read_file(dir_.file("s.json")))), expected);
  MeshSpec obj = io::read_mesh_file(dir_.file("s.obj"));
  obj.fluid = FluidSide::outside;  // not in the file
  EXPECT_EQ(obj, expected);
  // Binary STL is single precision: the corners are the generator's rounded to float.
  MeshSpec rounded = in_first_appearance_order(expected);
  for (Vec3& p : rounded.vertices)
    for (int k = 0; k < 3; ++k) {
      volatile float f = static_cast<float>(p[k]);  // see tests/io: GCC 12.2 -O3 loop
      p[k] = static_cast<double>(f);
    }
  MeshSpec stl = io::read_mesh_file(dir_.file("s.stl"));
  stl.fluid = FluidSide::outside;
  EXPECT_EQ(stl, rounded);
  // A box's corners are floats: exact.
  ASSERT_EQ(
      run_sphbim(dir_, "mesh box --lo -1,0,0.5 --hi 2,0.25,4 --out " + quoted("b.stl")).status, 0);
  EXPECT_EQ(
      io::read_mesh_file(dir_.file("b.stl")),
      in_first_appearance_order(box_mesh(Vec3(-1, 0, 0.5), Vec3(2, 0.25, 4), FluidSide::inside)));
}

TEST_F(MeshCli, FileConvertsStlToTheWallJson) {
  ASSERT_EQ(run_sphbim(dir_, "mesh box --lo 0,0,0 --hi 1,1,1 --out " + quoted("b.obj")).status, 0);
  const Json j = wall("file " + quoted("b.obj") + " --fluid outside");
  EXPECT_EQ(mesh_of(j), box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), FluidSide::outside));
  const MeshRun run = run_sphbim(dir_, "mesh file " + quoted("none.stl"));
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "sphbim: error: wall.file: " + dir_.file("none.stl") + ": does not exist\n");
}

TEST_F(MeshCli, BadOptionsExit2NamingTheOptionAndLeaveNoFile) {
  const std::string out = " --out " + quoted("m.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"box --lo 0,0 --hi 1,1,1", "sphbim: error: --lo: needs 3 numbers x,y,z, not 2\n"},
      {"box --lo 0,0,0 --hi 1,1,1,1", "sphbim: error: --hi: needs 3 numbers x,y,z, not 4\n"},
      {"box --lo 0,0,0 --hi 1,-1,1", "sphbim: error: --hi: must exceed lo in every coordinate\n"},
      {"box --lo 0,zero,0 --hi 1,1,1", "--lo"},
      {"box --hi 1,1,1", "--lo is required"},
      {"box --lo 0,0,0 --hi 1,1,1 --fluid sideways", "--fluid: sideways not in {inside,outside}"},
      {"prism --polygon 0,0,1,0,1 --z0 0 --z1 1",
       "sphbim: error: --polygon: needs pairs x0,y0,x1,y1,... of at least 3 vertices, not 5 "
       "numbers\n"},
      {"prism --polygon 0,0,0,1,1,1,1,0 --z0 0 --z1 1",
       "sphbim: error: --polygon: must be counter-clockwise (its signed area is not positive)\n"},
      {"prism --polygon 0,0,1,0,1,1 --z0 1 --z1 1",
       "sphbim: error: --z1: must be finite and exceed z0\n"},
      {"cylinder --radius 0 --height 1 --segments 8",
       "sphbim: error: --radius: must be finite and positive\n"},
      {"cylinder --radius 1 --height 1 --segments 2",
       "sphbim: error: --segments: must be in [3, 1000000]\n"},
      {"cylinder --radius 1 --height 1 --segments 3.5", "--segments"},
      {"sphere --radius 1 --subdivisions 9", "sphbim: error: --subdivisions: must be in [0, 8]\n"},
      {"sphere --radius 1 --subdivisions 1 --out " + quoted("m.ply"),
       "sphbim: error: --out: cannot tell the format of " + dir_.file("m.ply") +
           ": name it .json (the scene's wall), .stl or .obj\n"},
      {"sphere --radius 1e39 --subdivisions 0 --out " + quoted("m.stl"),
       "sphbim: error: --out: vertex "},
      {"sphere --radius 1", "--subdivisions is required"},
      {"", "A subcommand is required"},
  };
  for (const auto& [args, message] : cases) {
    const bool has_out = args.find("--out") != std::string::npos;
    const MeshRun run = run_sphbim(dir_, "mesh " + args + (has_out ? "" : out));
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_TRUE(run.out.empty()) << args;
    EXPECT_NE(run.err.find(message), std::string::npos) << args << ": " << run.err;
    if (message.rfind("sphbim: error:", 0) == 0 && message.back() == '\n') {
      EXPECT_EQ(run.err, message) << args;
    }
    for (const auto& e : std::filesystem::directory_iterator(dir_.path())) {
      const std::string name = e.path().filename().string();
      EXPECT_TRUE(name == "stdout.txt" || name == "stderr.txt") << args << " left " << name;
    }
  }
}

}  // namespace
}  // namespace sphbim::test
