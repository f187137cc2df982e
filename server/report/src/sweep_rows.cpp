#include "report/sweep_rows.hpp"

#include "io/scene_json.hpp"

namespace sphbim::report {
namespace {

constexpr const char* kRdxKey = "particles.R_over_dx";
constexpr const char* kRdlKey = "faces.R_over_dl";

/// `j[outer][inner]` as a number, or kMissing.
double nested_number(const Json& j, const char* outer, const char* inner) {
  if (!j.is_object()) return kMissing;
  const auto o = j.find(outer);
  if (o == j.end() || !o->is_object()) return kMissing;
  const auto i = o->find(inner);
  return i != o->end() && i->is_number() ? i->get<double>() : kMissing;
}

double parameter_number(const Json& parameters, const char* key) {
  const auto it = parameters.find(key);
  return it != parameters.end() && it->is_number() ? it->get<double>() : kMissing;
}

/// The first of the candidates that is known.
double first_known(std::initializer_list<double> candidates) {
  for (const double c : candidates) {
    if (!std::isnan(c)) return c;
  }
  return kMissing;
}

}  // namespace

const std::vector<RowColumn>& row_columns() {
  static const std::vector<RowColumn> columns = {
      {"d_over_R", &Row::d_over_R},
      {"position_x", &Row::position_x},
      {"position_y", &Row::position_y},
      {"fluid_exact", &Row::fluid_exact},
      {"fluid_discrete", &Row::fluid_discrete},
      {"boundary_exact", &Row::boundary_exact},
      {"boundary_discrete", &Row::boundary_discrete},
      {"E_dx", &Row::E_dx},
      {"E_dl", &Row::E_dl},
      {"E_discr", &Row::E_discr},
      {"E_discr_rms", &Row::E_discr_rms},
      {"particles", &Row::particles},
      {"runs", &Row::runs},
      {"faces", &Row::faces},
      {"realizations", &Row::realizations},
      {"fluid_seconds", &Row::fluid_seconds},
      {"boundary_seconds", &Row::boundary_seconds},
  };
  return columns;
}

Row row_from_flat(const Json& flat_row) {
  Row row;
  for (const RowColumn& column : row_columns()) {
    const auto it = flat_row.find(column.name);
    if (it != flat_row.end() && it->is_number()) row.*column.member = it->get<double>();
  }
  if (std::isnan(row.realizations)) row.realizations = 1;
  return row;
}

void add_point(SweepRows& sweep, std::int64_t index, const Json& parameters,
               const std::vector<Json>& flat_rows, const Json& scene) {
  Point point;
  point.index = index;
  point.parameters = parameters.is_object() ? parameters : Json::object();
  point.R_over_dx = first_known({parameter_number(point.parameters, kRdxKey),
                                 nested_number(scene, "particles", "R_over_dx"),
                                 nested_number(sweep.base_scene, "particles", "R_over_dx")});
  point.R_over_dl = first_known({parameter_number(point.parameters, kRdlKey),
                                 nested_number(scene, "faces", "R_over_dl"),
                                 nested_number(sweep.base_scene, "faces", "R_over_dl")});
  // A base scene that leaves them out has the engine's defaults.
  if (std::isnan(point.R_over_dx)) point.R_over_dx = Scene{}.particles.R_over_dx;
  if (std::isnan(point.R_over_dl)) point.R_over_dl = Scene{}.faces.R_over_dl;
  const std::size_t position = sweep.points.size();
  sweep.points.push_back(std::move(point));
  for (const Json& flat : flat_rows) {
    Row row = row_from_flat(flat);
    row.point = position;
    sweep.rows.push_back(row);
  }
}

Scene base_scene(const SweepRows& sweep) {
  if (!sweep.base_scene_known) return Scene{};
  return io::scene_from_json(sweep.base_scene);
}

}  // namespace sphbim::report
