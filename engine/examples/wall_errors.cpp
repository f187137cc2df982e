// The engine as a library: the paper's default scene (Wendland C2 kernel, phi = x + 1, the plane
// wall x = 0, the probe on the wall) at a few particle and face resolutions, then Table I.
#include <cmath>
#include <cstdio>
#include <exception>
#include <optional>
#include <sphbim/sphbim.hpp>

namespace {

// An error the scene's outputs asked for (all by default); one realization (no disorder)
// gives one value, none when it is undefined.
double value(const std::optional<sphbim::ErrorValue>& error) {
  return error && error->value ? *error->value : std::nan("");
}

void print_errors_at_the_wall() {
  std::printf("%6s %6s %12s %12s %12s\n", "R/dx", "R/dl", "E_dx", "E_dl", "E_discr");
  for (double R_over_dx : {2.0, 4.0, 8.0}) {
    for (double R_over_dl : {2.0, 4.0}) {
      sphbim::Scene scene{};
      scene.particles.R_over_dx = R_over_dx;
      scene.faces.R_over_dl = R_over_dl;
      const sphbim::SceneResult result = sphbim::evaluate(scene);
      const sphbim::ProbeResult& wall = result.probes.front();
      std::printf("%6.2f %6.2f %12.4e %12.4e %12.4e\n", R_over_dx, R_over_dl, value(wall.E_dx),
                  value(wall.E_dl), value(wall.E_discr));
    }
  }
}

void print_table1() {
  std::printf("\nTable I: the R/dl where |eps_dl| = |eps_dx| at the wall\n");
  std::printf("%6s %8s %8s\n", "R/dx", "R/dl", "dl/dx");
  for (const sphbim::Table1Row& row : sphbim::solve_table1(sphbim::Scene{}, {2, 2.5, 3, 3.5, 4}))
    std::printf("%6.2f %8.4f %8.4f\n", row.R_over_dx, row.R_over_dl, row.dl_over_dx);
}

}  // namespace

int main() {
  try {
    std::printf("sphbim engine %s\n\n", sphbim::engine_version());
    print_errors_at_the_wall();
    print_table1();
    return 0;
  } catch (const std::exception& error) {  // sphbim::InvalidScene, sphbim::NumericalError
    std::fprintf(stderr, "wall_errors: %s\n", error.what());
    return 1;
  }
}
