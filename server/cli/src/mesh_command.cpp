// `sphbim mesh box|prism|cylinder|sphere OPTIONS [--fluid inside|outside] [--out FILE]`: a closed
// triangle mesh wall from the engine's generators, as the scene JSON's "wall" object
// ({"type": "mesh", "vertices", "triangles", "fluid"}) on standard output or in FILE (.json,
// .stl binary, .obj). `sphbim mesh file PATH` converts an STL or OBJ file the same way. Bad
// arguments exit with status 2 naming the option; the file is written whole or not at all.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "cli/cli_support.hpp"
#include "cli/commands.hpp"
#include "io/mesh_file.hpp"
#include "sphbim/mesh_wall.hpp"

namespace sphbim::cli {
namespace {

struct MeshOptions {
  std::string solid;  ///< the chosen subcommand
  std::vector<double> lo, hi, polygon;
  double z0 = 0, z1 = 0, radius = 0, height = 0;
  int segments = 0, subdivisions = 0;
  std::string file;
  std::string fluid = "inside";
  std::string out;  ///< empty: standard output
};

enum class Format { json, stl, obj };

Format format_of(const std::string& out) {
  std::string extension = std::filesystem::path(out).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".json") return Format::json;
  if (extension == ".stl") return Format::stl;
  if (extension == ".obj") return Format::obj;
  throw io::InputError("--out", "cannot tell the format of " + out +
                                    ": name it .json (the scene's wall), .stl or .obj");
}

Vec3 point3(const std::vector<double>& xyz, const std::string& option) {
  if (xyz.size() != 3)
    throw io::InputError(option, "needs 3 numbers x,y,z, not " + std::to_string(xyz.size()));
  return {xyz[0], xyz[1], xyz[2]};
}

std::vector<Vec2> polygon_of(const std::vector<double>& xy) {
  if (xy.size() % 2 != 0 || xy.size() < 6)
    throw io::InputError("--polygon", "needs pairs x0,y0,x1,y1,... of at least 3 vertices, not " +
                                          std::to_string(xy.size()) + " numbers");
  std::vector<Vec2> polygon;
  for (std::size_t i = 0; i < xy.size(); i += 2) polygon.emplace_back(xy[i], xy[i + 1]);
  return polygon;
}

MeshSpec generate(const MeshOptions& o, FluidSide fluid) {
  if (o.solid == "box") return box_mesh(point3(o.lo, "--lo"), point3(o.hi, "--hi"), fluid);
  if (o.solid == "prism") return prism_mesh(polygon_of(o.polygon), o.z0, o.z1, fluid);
  if (o.solid == "cylinder") return cylinder_mesh(o.radius, o.height, o.segments, fluid);
  if (o.solid == "sphere") return sphere_mesh(o.radius, o.subdivisions, fluid);
  MeshSpec mesh = io::read_mesh_file(o.file);
  mesh.fluid = fluid;
  return mesh;
}

/// The generators throw std::invalid_argument("radius: must be ..."): the argument is the
/// option without its dashes.
MeshSpec generate_or_refuse(const MeshOptions& o, FluidSide fluid) {
  try {
    return generate(o, fluid);
  } catch (const io::InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const std::size_t colon = message.find(": ");
    if (colon == std::string::npos) throw io::InputError("mesh " + o.solid, message);
    throw io::InputError("--" + message.substr(0, colon), message.substr(colon + 2));
  }
}

void write(const MeshSpec& mesh, Format format, std::ostream& out) {
  switch (format) {
    case Format::json:
      out << io::mesh_wall_json(mesh).dump() << '\n';
      return;
    case Format::stl:
      io::write_stl(mesh, out);
      return;
    case Format::obj:
      io::write_obj(mesh, out);
      return;
  }
}

int run_mesh(const MeshOptions& o) {
  // 1. Every option checked, then the mesh.
  const Format format = o.out.empty() ? Format::json : format_of(o.out);
  const MeshSpec mesh =
      generate_or_refuse(o, o.fluid == "outside" ? FluidSide::outside : FluidSide::inside);
  // 2. Standard output, or the file whole or not at all.
  if (o.out.empty()) {
    write(mesh, format, std::cout);
  } else {
    AtomicFile file(o.out, "--out");
    try {
      write(mesh, format, file.out());
    } catch (const std::range_error& e) {  // a coordinate beyond single precision (.stl)
      throw io::InputError("--out", e.what());
    }
    file.commit();
  }
  std::cerr << "sphbim: mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
            << " triangles" << (o.out.empty() ? std::string() : ", written to " + o.out) << '\n';
  return kExitOk;
}

/// --lo 0,0,0 or --lo 0 0 0 (and --polygon likewise): any count, checked by run_mesh.
CLI::Option* add_numbers(CLI::App* sub, const std::string& name, std::vector<double>& values,
                         const std::string& description) {
  return sub->add_option(name, values, description)
      ->delimiter(',')
      ->expected(1, 1 << 20)
      ->required();
}

CLI::App* add_solid(CLI::App* mesh, const std::shared_ptr<MeshOptions>& o, const std::string& name,
                    const std::string& description) {
  CLI::App* sub = mesh->add_subcommand(name, description);
  sub->add_option("--fluid", o->fluid, "The fluid's side of the wall")
      ->check(CLI::IsMember({"inside", "outside"}))
      ->capture_default_str();
  sub->add_option("--out", o->out,
                  "Write FILE instead of standard output: .json (the wall), .stl (binary, single "
                  "precision) or .obj");
  sub->parse_complete_callback([o, name] { o->solid = name; });
  return sub;
}

}  // namespace

Command add_mesh_command(CLI::App& app) {
  auto o = std::make_shared<MeshOptions>();
  CLI::App* mesh = app.add_subcommand(
      "mesh", "Write a closed triangle mesh wall (scene JSON, STL or OBJ) of a simple solid");
  mesh->require_subcommand(1);

  CLI::App* box = add_solid(mesh, o, "box", "The box [lo, hi]: 8 vertices, 12 triangles");
  add_numbers(box, "--lo", o->lo, "The low corner x,y,z");
  add_numbers(box, "--hi", o->hi, "The high corner x,y,z (above lo in every coordinate)");

  CLI::App* prism =
      add_solid(mesh, o, "prism", "The right prism over a simple counter-clockwise polygon in xy");
  add_numbers(prism, "--polygon", o->polygon, "The polygon's vertices x0,y0,x1,y1,...");
  prism->add_option("--z0", o->z0, "The bottom")->required();
  prism->add_option("--z1", o->z1, "The top, above z0")->required();

  CLI::App* cylinder = add_solid(mesh, o, "cylinder",
                                 "The prism over a regular polygon about the z axis, z in [0, h]");
  cylinder->add_option("--radius", o->radius, "The polygon's circumradius")->required();
  cylinder->add_option("--height", o->height, "The height")->required();
  cylinder->add_option("--segments", o->segments, "The polygon's sides (3 to 1000000)")->required();

  CLI::App* sphere =
      add_solid(mesh, o, "sphere", "The icosphere about the origin: 20 4^subdivisions triangles");
  sphere->add_option("--radius", o->radius, "The radius")->required();
  sphere->add_option("--subdivisions", o->subdivisions, "Splits of the icosahedron (0 to 8)")
      ->required();

  CLI::App* file = add_solid(mesh, o, "file", "Convert an STL (binary or ASCII) or OBJ file");
  file->add_option("path", o->file, "The .stl or .obj file")->required();

  return {mesh, [o] { return run_mesh(*o); }};
}

}  // namespace sphbim::cli
