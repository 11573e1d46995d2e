// What registration allocates once warm, counted by replacing the global
// operator new in this binary (its own, so no other suite is affected):
//  - association (odometry/association.hpp) through the keyframes'
//    NearestGrid, and the build of the one residual block (CostModel):
//    nothing, for any pose and any number of correspondences up to the
//    largest seen;
//  - a whole align(): nothing, for any number of correspondences up to the
//    largest seen, whatever the size of the round before (the solver works
//    on four square-root rows, square_root_rows.hpp; when it took the
//    correspondences' own rows, it resized its rows-long buffers whenever a
//    round had another size than the one before). With ceres::Solve it
//    allocated 98 times a round (its program, evaluator and linear solver);
//    with one residual block per correspondence, about one block per
//    correspondence.
#include <gtest/gtest.h>

#include <atomic>
#include <span>
#include <vector>

#include "bfar/odometry/association.hpp"
#include "bfar/odometry/cost_model.hpp"
#include "bfar/odometry/registration.hpp"
#include "../counting_new.hpp"
#include "registration_scene.hpp"
#include "../test_units.hpp"

namespace {
long long allocations() { return g_news.load(std::memory_order_relaxed); }
}  // namespace

namespace bfar::odometry {
namespace {

using bfar::test::kRadPerDeg;
const io::Pose2 kTruth{0.5, -0.3, 3.0 * kRadPerDeg};

TEST(RegistrationAllocation, AssociationAndBuildAllocateNothingOnceWarm) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  const RegistrationSettings settings;
  std::vector<Correspondence> matches;
  const std::unique_ptr<CostModel> model = make_cost_model(CostKind::p2p);
  const auto round = [&](const io::Pose2& pose, double gate) {
    associate(scene.source, scene.window, pose, gate, settings, matches);
    model->clear(settings.loss, settings.loss_scale);
    for (const Correspondence& m : matches) {
      model->add(scene.source[m.source], scene.window[m.keyframe].points[m.target], m.weight);
    }
  };
  // Warm: the coarse gate finds the most correspondences.
  round(io::Pose2{}, 6.0);
  const std::size_t most = matches.size();
  ASSERT_GT(most, 200u);
  const long long before = allocations();
  std::size_t fewest = most;
  for (int k = 0; k < 50; ++k) {
    const io::Pose2 pose{0.02 * k - 0.5, 0.01 * k, (0.1 * k - 2.0) * kRadPerDeg};
    round(pose, k % 2 == 0 ? 6.0 : 3.0);
    fewest = std::min(fewest, matches.size());
  }
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_LT(fewest, most);  // the rounds did differ in size
  EXPECT_EQ(model->size(), matches.size());
}

// Allocations of one align() of `source` (settings fixed so that both
// sizes run one round of all max_iterations iterations), after one of the
// same size when `warm_same_size`.
long long align_allocations(Registration& registration, std::span<const SurfacePoint> source,
                            const KeyframeWindow& window, int& iterations,
                            bool warm_same_size = true) {
  RegistrationSettings settings;
  settings.max_rounds = 1;
  settings.coarse_association_factor = 1.0;
  settings.max_iterations = 3;
  settings.solver_function_tolerance = 1e-15;  // no tolerance stop: all 3 iterations
  const io::Pose2 guess{-0.4, 0.3, 1.0 * kRadPerDeg};
  if (warm_same_size) registration.align(source, window, guess, settings);
  const long long before = allocations();
  const RegistrationResult r = registration.align(source, window, guess, settings);
  iterations = r.iterations;
  return allocations() - before;
}

TEST(RegistrationAllocation, AlignAllocatesTheSameForAnyNumberOfCorrespondences) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  Registration registration;
  int iterations_all = 0, iterations_quarter = 0;
  // The quarter first: the buffers then grow for the whole source, and the
  // quarter runs on them again afterwards.
  align_allocations(registration, std::span(scene.source).first(scene.source.size() / 4),
                    scene.window, iterations_quarter);
  const long long all = align_allocations(registration, scene.source, scene.window, iterations_all);
  const long long quarter =
      align_allocations(registration, std::span(scene.source).first(scene.source.size() / 4),
                        scene.window, iterations_quarter);
  ASSERT_EQ(iterations_all, iterations_quarter);  // the same solver work
  EXPECT_EQ(all, 0);
  EXPECT_EQ(quarter, 0);
  RecordProperty("allocations_per_align", static_cast<int>(all));
}

TEST(RegistrationAllocation, AlignAllocatesNothingWhenTheRoundSizeChanges) {
  test::RegistrationScene scene;
  ASSERT_NO_FATAL_FAILURE(test::make_registration_scene(kTruth, scene));
  const std::span<const SurfacePoint> all(scene.source);
  Registration registration;
  int iterations = 0;
  align_allocations(registration, all, scene.window, iterations);  // the largest, warm
  long long total = 0;
  for (const std::size_t n : {all.size() / 4, all.size(), all.size() / 2, all.size() / 3}) {
    total += align_allocations(registration, all.first(n), scene.window, iterations, false);
  }
  EXPECT_EQ(total, 0);
}

}  // namespace
}  // namespace bfar::odometry
