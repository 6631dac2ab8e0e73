// Tests of the shared parameter checks: what each accepts and rejects, and
// the one message form "<Kind> '<name>': parameter '<param>' is <value>;
// expected <expectation>".
#include <blockwork/blocks/block_checks.h>

#include "block_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kOk = "(no error)";

TEST(BlockChecks, FormatDoubleIsShortestRoundTrip) {
  EXPECT_EQ(block_checks::FormatDouble(0.1), "0.1");
  EXPECT_EQ(block_checks::FormatDouble(100.0), "100");
  EXPECT_EQ(block_checks::FormatDouble(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(block_checks::FormatDouble(kInf), "inf");
  EXPECT_EQ(block_checks::FormatVector(Vec({1, 2, 3, 4, 5, 6, 7, 8, 9})),
            "[1, 2, 3, 4, 5, 6, 7, 8, ... (9 entries)]");
}

TEST(BlockChecks, ThrowHasTheOneMessageForm) {
  EXPECT_EQ(ErrorOf([] { block_checks::Throw("Kind", "b", "p", "3", "something else"); }),
            "Kind 'b': parameter 'p' is 3; expected something else");
}

TEST(BlockChecks, ScalarRanges) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckPositive("K", "b", "p", 1e-300); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckPositive("K", "b", "p", 0.0); }),
            "K 'b': parameter 'p' is 0; expected a finite value > 0");
  EXPECT_EQ(ErrorOf([] { CheckPositive("K", "b", "p", kInf); }),
            "K 'b': parameter 'p' is inf; expected a finite value > 0");
  EXPECT_EQ(ErrorOf([] { CheckNonNegative("K", "b", "p", 0.0); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckNonNegative("K", "b", "p", -0.5); }),
            "K 'b': parameter 'p' is -0.5; expected a finite value >= 0");
  EXPECT_EQ(ErrorOf([] { CheckNonNegative("K", "b", "p", kNaN); }),
            "K 'b': parameter 'p' is nan; expected a finite value >= 0");
}

TEST(BlockChecks, FiniteScalar) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckFinite("K", "b", "p", -1e308); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckFinite("K", "b", "p", kNaN); }),
            "K 'b': parameter 'p' is nan; expected a finite value");
  EXPECT_EQ(ErrorOf([] { CheckFinite("K", "b", "p", -kInf); }),
            "K 'b': parameter 'p' is -inf; expected a finite value");
}

TEST(BlockChecks, AtLeastIncludesTheMinimum) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckAtLeast("K", "b", "phi", 1.0, 1.0); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckAtLeast("K", "b", "phi", 7.5, 1.0); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckAtLeast("K", "b", "phi", 0.5, 1.0); }),
            "K 'b': parameter 'phi' is 0.5; expected a finite value >= 1");
  EXPECT_EQ(ErrorOf([] { CheckAtLeast("K", "b", "phi", kInf, 1.0); }),
            "K 'b': parameter 'phi' is inf; expected a finite value >= 1");
  EXPECT_EQ(ErrorOf([] { CheckAtLeast("K", "b", "phi", kNaN, -2.5); }),
            "K 'b': parameter 'phi' is nan; expected a finite value >= -2.5");
}

TEST(BlockChecks, NonNegativeOrInfAcceptsOnlyPlusInfinity) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", 0.0); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", 10.0); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", kInf); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", -1.0); }),
            "K 'b': parameter 'cap' is -1; expected a value >= 0 (inf allowed)");
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", -kInf); }),
            "K 'b': parameter 'cap' is -inf; expected a value >= 0 (inf allowed)");
  EXPECT_EQ(ErrorOf([] { CheckNonNegativeOrInf("K", "b", "cap", kNaN); }),
            "K 'b': parameter 'cap' is nan; expected a value >= 0 (inf allowed)");
}

TEST(BlockChecks, VectorRangesNameTheEntry) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckPositive("K", "b", "v", Vec({1.0, 2.0})); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckPositive("K", "b", "v", Vec({1.0, 0.0})); }),
            "K 'b': parameter 'v' is [1, 0]; expected every entry finite and > 0 (entry 1 is not)");
  EXPECT_EQ(ErrorOf([] { CheckNonNegative("K", "b", "v", Vec({0.0, 0.0})); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckNonNegative("K", "b", "v", Vec({kNaN, 0.0})); }),
            "K 'b': parameter 'v' is [nan, 0]; expected every entry finite and >= 0 (entry 0 is not)");
  EXPECT_EQ(ErrorOf([] { CheckFinite("K", "b", "v", Vec({0.0, -kInf})); }),
            "K 'b': parameter 'v' is [0, -inf]; expected every entry finite (entry 1 is not)");
}

TEST(BlockChecks, ZeroOrOne) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckZeroOrOne("K", "b", "sigma", Vec({1.0, 0.0, -0.0})); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckZeroOrOne("K", "b", "sigma", Vector(0)); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckZeroOrOne("K", "b", "sigma", Vec({1.0, 0.5})); }),
            "K 'b': parameter 'sigma' is [1, 0.5]; expected every entry 0 or 1 (entry 1 is not)");
  EXPECT_EQ(ErrorOf([] { CheckZeroOrOne("K", "b", "sigma", Vec({kNaN, 1.0})); }),
            "K 'b': parameter 'sigma' is [nan, 1]; expected every entry 0 or 1 (entry 0 is not)");
  EXPECT_EQ(ErrorOf([] { CheckZeroOrOne("K", "b", "sigma", Vec({std::nextafter(1.0, 2.0), 0.0})); }),
            "K 'b': parameter 'sigma' is [1.0000000000000002, 0]; expected every entry 0 or 1 (entry 0 is not)");
}

TEST(BlockChecks, Sizes) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckSize("K", "b", "size", 1); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckSize("K", "b", "size", 0); }),
            "K 'b': parameter 'size' is 0; expected a size > 0");
  EXPECT_EQ(ErrorOf([] { CheckSizes("K", "b", "sizes", {}); }),
            "K 'b': parameter 'sizes' is empty; expected at least one size");
  EXPECT_EQ(ErrorOf([] { CheckSizes("K", "b", "sizes", {2, 0}); }),
            "K 'b': parameter 'sizes' is [2, 0]; expected every size > 0");
  EXPECT_EQ(ErrorOf([] { CheckVectorSize("K", "b", "x0", Vector(3), 3); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckVectorSize("K", "b", "x0", Vector(2), 3); }),
            "K 'b': parameter 'x0' is of size 2; expected size 3");
}

TEST(BlockChecks, VectorSizeOrEmpty) {
  using namespace block_checks;
  EXPECT_EQ(ErrorOf([] { CheckVectorSizeOrEmpty("K", "b", "p0", Vector(0), 5); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckVectorSizeOrEmpty("K", "b", "p0", Vector(5), 5); }), kOk);
  EXPECT_EQ(ErrorOf([] { CheckVectorSizeOrEmpty("K", "b", "p0", Vector(3), 5); }),
            "K 'b': parameter 'p0' is of size 3; expected size 5 or empty");
  EXPECT_EQ(ErrorOf([] { CheckVectorSizeOrEmpty("K", "b", "p0", Vector(6), 5); }),
            "K 'b': parameter 'p0' is of size 6; expected size 5 or empty");
}

}  // namespace
}  // namespace blockwork
