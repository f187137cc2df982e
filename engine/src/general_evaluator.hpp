#pragma once
// The Evaluator's general 2D path (detail::uses_general_path): polygon walls, probes anywhere
// in the fluid, any reported direction, and the divergence of a vector field. Its terms are
// cached by what each depends on, as on the planar path: the references on the kernel, field,
// operator and probe; the fluid sum also on the particles, the boundary sum on the faces.
// The wall is not in the keys: the caches are emptied whenever the wall changes (a sweep
// varies the discretisation, rarely the wall).

#include <array>
#include <optional>
#include <unordered_map>
#include <vector>

#include "evaluation_support.hpp"
#include "general_wall.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::detail {

class GeneralEvaluator {
 public:
  /// Evaluates a validated scene that uses the general path.
  SceneResult evaluate(const Scene& scene, const Kernel& kernel, const TimingOptions& timing,
                       WorkCounters& counters);
  void clear();
  std::size_t entries() const { return references_.size() + fluid_.size() + boundary_.size(); }

 private:
  /// Per field of the quantity: the gradient's field, or the divergence's two components.
  using PerField = std::array<Vec2, 2>;
  struct Reference {
    bool initialized = false;  ///< false while (or if) computing it threw
    Scalar gamma = 1;
    PerField exact_gradient{};
    std::optional<PerField> fluid, boundary, smoothed;
    Scalar fluid_error = 0, boundary_error = 0;  ///< estimates, summed over the fields
  };
  struct Discrete {
    bool computed = false;  ///< false while (or if) computing it threw
    std::vector<PerField> values;  ///< per realization of the disorder (one when ordered)
    Scalar points = 0;             ///< mean over the realizations
    Scalar seconds = 0;
    int repetitions = 1;
  };

  bool same_wall(const Scene& scene) const;
  ProbeResult assemble(const Scene& scene, const Vec2& x, Scalar d_over_R, const Reference& ref,
                       const Discrete* fluid, bool fluid_reused, const Discrete* boundary,
                       bool boundary_reused);

  std::optional<WallType> wall_type_;
  PolygonSpec polygon_;
  Scalar wall_R_ = 0;
  std::optional<PolygonWall> geometry_;  ///< the wall the lattice and references see
  std::unordered_map<TermKey, Reference, TermKeyHash> references_;
  std::unordered_map<TermKey, Discrete, TermKeyHash> fluid_;
  std::unordered_map<TermKey, Discrete, TermKeyHash> boundary_;
  // Scratch, reused across probes and scenes.
  std::vector<PieceInSupport> near_, near_faces_, near_reach_;
  std::vector<Vec2> sites_, particles_;
  std::vector<SiteIndex> indices_;
  std::vector<std::optional<Scalar>> samples_;
  std::vector<FacePoint> face_points_;
};

}  // namespace sphbim::detail
