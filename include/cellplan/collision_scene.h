// Collision checking of the robot against the cell and itself (FCL).
//
// The scene (immutable, shared by threads) holds FCL BVH models (OBBRSS) of every
// link and object, built once per cell, the pairs to check and the allowed-collision
// list; a checker (one per thread, Drake's checker/context split) holds the poses and
// the counters.
//
// Guarantees:
// - A configuration is in collision when any checked pair is closer than the
//   clearance margin (touching counts). Intersection is found by FCL's exact
//   triangle tests; containment (a body wholly inside a closed mesh) by a ray-parity
//   test of one vertex each way.
// - A path q(s) with |dq_a/ds| ≤ D_a is checked by conservative advancement: every
//   point of link l moves at most Σ_a R_al·D_a·Δs over a step Δs, R_al bounding the
//   distance of link l's geometry from joint a's axis over all configurations. At each
//   sample the pair distances d_p are measured and the next step is
//   Δs = min_p (d_p − clearance) / B_p, B_p the pair's motion bound; so no contact,
//   however thin the geometry, can occur between samples. A pair within 10 µm of the
//   clearance counts as blocked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cellplan/feasibility.h"
#include "cellplan/planner.h"

namespace cellplan {

/// The carried part (task.part's geometry) as a body of the scene: attached to `link`
/// (the guided frame), its shapes placed in that link's frame; checked only when a check
/// says the hand holds it (Holding), against the objects and the links not rigidly fixed
/// to `link`.
struct CarriedPartGeometry {
  std::vector<Geometry> shapes;
  int link = -1;
  std::string name = "part";
};

namespace detail {
struct SceneData;
struct CheckerData;
}  // namespace detail

/// The covers the search measures on (planner.collision.geometry hulls): how many
/// meshes have one, their hulls, the largest excess of a hull over its part (m), how
/// many came from the disk cache, and the triangles they stand for.
struct CoverSummary {
  int meshes = 0;
  int hulls = 0;
  double max_excess = 0.0;
  int cached = 0;
  long long triangles = 0;
};

/// Why a pair of bodies is not checked.
struct AllowedPair {
  std::string a, b;
  std::string reason;  ///< "adjacent", "always in contact (sampled)", "declared"
};

class CollisionScene {
 public:
  /// Throws InputError for an allowed pair naming an unknown link, or a mesh with
  /// no triangles. `seed` drives the sampling of always- and never-touching pairs.
  CollisionScene(const RobotModel& model, const PlanningGroup& group, const std::vector<WorldObject>& objects,
                 const CollisionOptions& options, const CarriedPartGeometry& part = {}, std::uint64_t seed = 1);
  /// The cell's scene: its robot, objects, planner.collision, carried part and seed.
  explicit CollisionScene(const Cell& cell);
  /// The cell's scene with other collision options.
  CollisionScene(const Cell& cell, const CollisionOptions& options);
  ~CollisionScene();
  CollisionScene(CollisionScene&&) noexcept;

  const std::vector<AllowedPair>& allowed_pairs() const;
  int num_checked_pairs() const;  ///< without the carried part's pairs
  int num_part_pairs() const;     ///< the carried part against objects and links
  double clearance() const;
  CoverSummary cover_summary() const;

 private:
  friend class CollisionChecker;
  std::shared_ptr<const detail::SceneData> data_;
};

/// The link pairs a cell could leave out of the self-collision checks, as MoveIt's setup
/// assistant finds them: adjacent links, and pairs always or never in contact in
/// `samples` seeded random configurations (within the joint limits), each with its reason.
/// Pairs the cell already allows (planner.collision.allowed, robot.srdf) are not repeated.
/// For `cellplan check --suggest-allowed`, which prints them as lines to paste.
std::vector<AllowedPair> suggested_allowed_pairs(const Cell& cell, int samples);

/// The per-thread context: poses, scratch and counters.
class CollisionChecker : public FeasibilityChecker {
 public:
  explicit CollisionChecker(const CollisionScene& scene);
  ~CollisionChecker() override;

  using FeasibilityChecker::check_configuration;
  using FeasibilityChecker::check_path;
  using FeasibilityChecker::proximity;
  ContactReport check_configuration(const Eigen::VectorXd& q, const Holding& holding) override;
  MotionReport check_path(const std::function<Eigen::VectorXd(double)>& q_of_s, const Eigen::VectorXd& speed_bound,
                          const Holding& holding, double approach_resolution) override;
  ContactReport proximity(const Eigen::VectorXd& q, const Holding& holding) override;
  std::vector<ContactReport> colliding_pairs(const Eigen::VectorXd& q, const Holding& holding) override;
  std::vector<std::string> part_contacts(const Eigen::VectorXd& q) override;

  std::unique_ptr<FeasibilityChecker> fork() const override;
  void absorb(const FeasibilityChecker& fork) override;
  /// On a scene with covers: a checker measuring the exact meshes (made once, kept);
  /// else this one.
  FeasibilityChecker& verifier() override;

  long long configuration_checks() const;
  long long distance_queries() const;

 private:
  explicit CollisionChecker(std::shared_ptr<const detail::SceneData> scene);
  std::shared_ptr<const detail::SceneData> scene_;
  std::unique_ptr<detail::CheckerData> data_;
  std::unique_ptr<CollisionChecker> exact_;  ///< verifier(), once asked for
};

}  // namespace cellplan
