#include "report/scene_vtk.hpp"

#include <charconv>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace sphbim::report {
namespace {

/// Appends x in the shortest form that reads back to the same double.
void append_number(std::string& out, double x) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  out.append(text, end);
}
void append_integer(std::string& out, long long n) {
  char text[24];
  const auto end = std::to_chars(text, text + sizeof text, n).ptr;
  out.append(text, end);
}

/// Every point of the document in order, with its role, normal and weight.
struct Points {
  std::vector<Vec3> position, normal;
  std::vector<double> weight;
  std::vector<int> role;
  void add(const Vec3& p, VtkRole r, const Vec3& n = Vec3::Zero(), double w = 0.0) {
    position.push_back(p);
    normal.push_back(n);
    weight.push_back(w);
    role.push_back(static_cast<int>(r));
  }
};

void data_array(std::string& out, const char* type, const char* name, int components,
                const std::string& values) {
  out += "        <DataArray type=\"";
  out += type;
  out += "\"";
  if (name != nullptr) {
    out += " Name=\"";
    out += name;
    out += "\"";
  }
  if (components > 1) {
    out += " NumberOfComponents=\"";
    append_integer(out, components);
    out += "\"";
  }
  out += " format=\"ascii\">\n";
  out += values;
  out += "\n        </DataArray>\n";
}

std::string vectors(const std::vector<Vec3>& v) {
  std::string out;
  for (const Vec3& p : v) {
    for (int c = 0; c < 3; ++c) {
      append_number(out, p[c]);
      out += ' ';
    }
  }
  if (!out.empty()) out.pop_back();
  return out;
}
template <class T>
std::string scalars(const std::vector<T>& v) {
  std::string out;
  for (const T x : v) {
    if constexpr (std::is_floating_point_v<T>) {
      append_number(out, x);
    } else {
      append_integer(out, x);
    }
    out += ' ';
  }
  if (!out.empty()) out.pop_back();
  return out;
}

/// The cells of `size` points each that `connectivity` lists, with their offsets.
void cells(std::string& out, const char* element, const std::vector<long long>& connectivity,
           int size) {
  std::vector<long long> offsets;
  for (std::size_t c = 1; c <= connectivity.size() / static_cast<std::size_t>(size); ++c)
    offsets.push_back(static_cast<long long>(c) * size);
  out += "      <";
  out += element;
  out += ">\n";
  data_array(out, "Int64", "connectivity", 1, scalars(connectivity));
  data_array(out, "Int64", "offsets", 1, scalars(offsets));
  out += "      </";
  out += element;
  out += ">\n";
}

}  // namespace

std::string scene_vtp(const SceneDiscretization& d) {
  if (d.dimension != 3)
    throw InvalidScene("dimension", "VTK is written for 3D scenes; a 2D scene is drawn as SVG");
  Points points;
  for (const Vec3& v : d.surface.vertices) points.add(v, VtkRole::wall);
  std::vector<long long> triangles;
  for (const auto& t : d.surface.triangles)
    for (const int i : t) triangles.push_back(i);
  std::vector<long long> verts;
  auto add_vertex = [&](const Vec3& p, VtkRole r, const Vec3& n = Vec3::Zero(), double w = 0.0) {
    verts.push_back(static_cast<long long>(points.position.size()));
    points.add(p, r, n, w);
  };
  for (const FaceQuadraturePoint& q : d.face_points)
    if (q.in_support) add_vertex(q.position, VtkRole::face_point, q.normal_out, q.weight);
  for (const Vec3& p : d.particles) add_vertex(p, VtkRole::particle);
  for (std::size_t p = 0; p < d.probes.size(); ++p)
    add_vertex(d.probes[p], p == d.probe ? VtkRole::drawn_probe : VtkRole::probe);
  // VTK orders a piece's cells as its Verts, then Lines, Strips and Polys; a vertex cell has its
  // point's role.
  std::vector<int> cell_roles;
  for (const long long v : verts) cell_roles.push_back(points.role[static_cast<std::size_t>(v)]);
  cell_roles.insert(cell_roles.end(), d.surface.triangles.size(), static_cast<int>(VtkRole::wall));

  std::string out = "<?xml version=\"1.0\"?>\n";
  out +=
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n";
  out += "    <Piece NumberOfPoints=\"";
  append_integer(out, static_cast<long long>(points.position.size()));
  out += "\" NumberOfVerts=\"";
  append_integer(out, static_cast<long long>(verts.size()));
  out += "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"";
  append_integer(out, static_cast<long long>(d.surface.triangles.size()));
  out += "\">\n";
  out += "      <PointData Scalars=\"role\" Normals=\"normal\">\n";
  data_array(out, "Int32", "role", 1, scalars(points.role));
  data_array(out, "Float64", "normal", 3, vectors(points.normal));
  data_array(out, "Float64", "weight", 1, scalars(points.weight));
  out += "      </PointData>\n      <CellData Scalars=\"role\">\n";
  data_array(out, "Int32", "role", 1, scalars(cell_roles));
  out += "      </CellData>\n      <Points>\n";
  data_array(out, "Float64", nullptr, 3, vectors(points.position));
  out += "      </Points>\n";
  cells(out, "Verts", verts, 1);
  cells(out, "Polys", triangles, 3);
  out += "    </Piece>\n  </PolyData>\n</VTKFile>\n";
  return out;
}

}  // namespace sphbim::report
