// The paper loop linearized at t = 4 s of the nominal run (docs/results.md,
// "Linearized about the contact phase").
#include <blockwork/diagrams/paper_linearization.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork::diagrams {
namespace {

using ::testing::HasSubstr;

TEST(PaperLinearization, NominalIsMarginalAndTheSlowFilterWiringGrowsAtOneKilohertz) {
  const std::vector<LoopLinearization> loops = LinearizePaperLoop(4.0, {"no_observer_slow_filter", "no_observer"});
  ASSERT_EQ(loops.size(), 3u);
  ASSERT_EQ(loops[0].eigenvalues.size(), 25);
  // Nominal: the rightmost eigenvalues are the adaptation states' zeros.
  EXPECT_LT(loops[0].eigenvalues[0].real(), 1e-6);
  EXPECT_GT(loops[0].eigenvalues[0].real(), -1e-6);
  EXPECT_THAT(DominantStates(loops[0], 0, 0.3)[0], HasSubstr("controller/friction_mrac."));
  // The boundary layer of the joint torque controller is narrower than the
  // default step in q: the step was cut (a secant gives +1e4 +- 3.5e4j).
  bool cut = false;
  for (const LinearizationWarning& w : loops[0].linearization.warnings)
    cut = cut || (w.block_path == "paper_closed_loop/robot_environment/arm" &&
                  w.reason.find("by paper_closed_loop/robot_environment/arm.q1 change") != std::string::npos);
  EXPECT_TRUE(cut);
  // no_observer_slow_filter at the same point: a pair near +1028 +- 4015j on
  // the filter's derivative state (e-folding 0.97 ms; the run diverges at 7.8 ms).
  const LoopLinearization& slow = loops[1];
  EXPECT_EQ(slow.set_steady.size(), 4u);
  EXPECT_NEAR(slow.eigenvalues[0].real(), 1028.0, 5.0);
  EXPECT_NEAR(std::abs(slow.eigenvalues[0].imag()), 4015.0, 5.0);
  EXPECT_THAT(DominantStates(slow, 0, 0.3)[0], HasSubstr("controller/tau_j_filter.z2_1"));
  // no_observer (omega_f = 5e4): no growing mode beyond the adaptation zeros.
  EXPECT_LT(loops[2].eigenvalues[0].real(), 1e-3);
}

TEST(PaperLinearization, AVariantStateWithoutARuleIsNamed) {
  EXPECT_THAT(test::ErrorOf([] { LinearizePaperLoop(0.1, {"no_such_variant"}); }),
              HasSubstr("no_such_variant"));
}

}  // namespace
}  // namespace blockwork::diagrams
