// The compiled serial N_Vector operations (framework/sundials/compiled_vector_ops.h): every
// generic N_V* function CVODE and ARKODE call gives exactly (memcmp) what a
// stock N_VNew_Serial vector gives with its default settings (fused and array
// ops disabled, so the generic wrappers run their fallback sequences), on the
// same pseudo-random data, for lengths 1, 2, 25 and 257, the special scalars
// the stock code branches on, aliased outputs and 1-5 vectors in the fused and
// array ops. Also: clones carry the ops, non-serial vectors are rejected, the
// ops do not allocate, and CVODE BDF / ARKODE DIRK runs on a stiff ODE take
// the same steps to the same bits with and without them.
#include <blockwork/framework/sundials/compiled_vector_ops.h>
#include <blockwork/framework/types.h>
#include "support/allocation_counter.h"

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace blockwork::simtest {
namespace {

constexpr sunindextype kLengths[] = {1, 2, 25, 257};
constexpr int kCounts[] = {1, 2, 3, 5};
// Every value the stock code branches on (1, -1, 0, and pairs with a == b,
// a == -b), plus general ones.
constexpr double kScalars[] = {1.0, -1.0, 0.0, 0.5, -0.5, 2.5, -1.75, 1e-3};
constexpr int kBankSize = 60;  // enough for Y[5][5], Z[5][5] and X[5]

struct Context {
  Context() { SUNContext_Create(nullptr, &ctx); }
  ~Context() { SUNContext_Free(&ctx); }
  SUNContext ctx{nullptr};
};

// kBankSize serial vectors of one length, stock or with the compiled ops.
class Bank {
 public:
  Bank(SUNContext ctx, sunindextype n, bool compiled) : n_(n) {
    for (int i = 0; i < kBankSize; ++i) {
      N_Vector v = N_VNew_Serial(n, ctx);
      if (compiled) UseCompiledVectorOps(v);
      v_.push_back(v);
    }
  }
  ~Bank() {
    for (N_Vector v : v_) N_VDestroy(v);
  }
  Bank(const Bank&) = delete;
  Bank& operator=(const Bank&) = delete;

  N_Vector operator[](int i) const { return v_[static_cast<std::size_t>(i)]; }
  sunindextype n() const { return n_; }

  // Deterministic data with exact zeros, ±1, ±2 and 0.5 among general values
  // (zeros for invtest / minquotient, ±1 / ±2 for constrmask, signs for masks).
  void Fill(std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    for (N_Vector v : v_) {
      double* d = N_VGetArrayPointer(v);
      for (sunindextype k = 0; k < n_; ++k) {
        switch (gen() % 16) {
          case 0: d[k] = 0.0; break;
          case 1: d[k] = 1.0; break;
          case 2: d[k] = -1.0; break;
          case 3: d[k] = 2.0; break;
          case 4: d[k] = -2.0; break;
          case 5: d[k] = 0.5; break;
          default: d[k] = static_cast<double>(gen() >> 11) * 0x1.0p-53 * 6.0 - 3.0;
        }
      }
    }
  }

 private:
  sunindextype n_;
  std::vector<N_Vector> v_;
};

// Runs an operation on a stock bank and on a compiled bank holding the same
// data, and expects every vector and every returned scalar to be bit-identical.
using Op = std::function<std::vector<double>(const Bank&)>;

class VectorOpsEquivalence : public ::testing::Test {
 protected:
  void Check(const std::string& what, const Op& op) {
    for (sunindextype n : kLengths) {
      Bank stock(context_.ctx, n, false), compiled(context_.ctx, n, true);
      ++seed_;
      stock.Fill(seed_);
      compiled.Fill(seed_);
      const std::vector<double> expected = op(stock);
      const std::vector<double> actual = op(compiled);
      ++checks_;
      const std::string where = what + ", n = " + std::to_string(n);
      ASSERT_EQ(expected.size(), actual.size()) << where;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        EXPECT_EQ(0, std::memcmp(&expected[k], &actual[k], sizeof(double)))
            << where << ": result " << k << " is " << actual[k] << ", stock " << expected[k];
      }
      for (int i = 0; i < kBankSize; ++i) {
        const void* e = N_VGetArrayPointer(stock[i]);
        const void* a = N_VGetArrayPointer(compiled[i]);
        ASSERT_EQ(0, std::memcmp(e, a, static_cast<std::size_t>(n) * sizeof(double)))
            << where << ": vector " << i << " differs";
      }
    }
  }
  ~VectorOpsEquivalence() override { EXPECT_GT(checks_, 0); }

  Context context_;
  std::uint64_t seed_{20240611};
  long checks_{0};
};

std::string Num(double v) { return std::to_string(v); }

// Vectors b[first], ..., b[first + count - 1] as an N_Vector array.
std::vector<N_Vector> Array(const Bank& b, int first, int count) {
  std::vector<N_Vector> a;
  for (int i = 0; i < count; ++i) a.push_back(b[first + i]);
  return a;
}

// Coefficients for the fused ops: c[0] as given, the rest cycling through kScalars.
std::vector<double> Coefficients(double c0, int count, int shift) {
  std::vector<double> c{c0};
  for (int i = 1; i < count; ++i) c.push_back(kScalars[(i + shift) % 8]);
  return c;
}

// ---- standard operations ---------------------------------------------------

// Aliasing patterns for z = f(x, y): bank indices of x, y, z.
struct Alias3 {
  const char* name;
  int x, y, z;
};
constexpr Alias3 kAlias3[] = {
    {"distinct", 0, 1, 2}, {"z == x", 0, 1, 0},      {"z == y", 0, 1, 1},
    {"x == y", 0, 0, 2},   {"x == y == z", 0, 0, 0}};

TEST_F(VectorOpsEquivalence, LinearSum) {
  for (double a : kScalars) {
    for (double b : kScalars) {
      for (const Alias3& al : kAlias3) {
        Check("N_VLinearSum(" + Num(a) + ", " + Num(b) + ") " + al.name, [&](const Bank& v) {
          N_VLinearSum(a, v[al.x], b, v[al.y], v[al.z]);
          return std::vector<double>{};
        });
      }
    }
  }
}

TEST_F(VectorOpsEquivalence, ElementwiseBinary) {
  for (const Alias3& al : kAlias3) {
    Check(std::string("N_VProd ") + al.name, [&](const Bank& v) {
      N_VProd(v[al.x], v[al.y], v[al.z]);
      return std::vector<double>{};
    });
    Check(std::string("N_VDiv ") + al.name, [&](const Bank& v) {
      N_VDiv(v[al.x], v[al.y], v[al.z]);
      return std::vector<double>{};
    });
  }
}

TEST_F(VectorOpsEquivalence, ElementwiseUnary) {
  for (int z : {1, 0}) {  // distinct output, in place
    const std::string alias = z == 0 ? " z == x" : " distinct";
    for (double c : kScalars) {
      Check("N_VScale(" + Num(c) + ")" + alias, [&](const Bank& v) {
        N_VScale(c, v[0], v[z]);
        return std::vector<double>{};
      });
      Check("N_VAddConst(" + Num(c) + ")" + alias, [&](const Bank& v) {
        N_VAddConst(v[0], c, v[z]);
        return std::vector<double>{};
      });
      Check("N_VConst(" + Num(c) + ")", [&](const Bank& v) {
        N_VConst(c, v[z]);
        return std::vector<double>{};
      });
    }
    for (double c : {0.0, 0.5, 1.0, 2.0, 2.5}) {
      Check("N_VCompare(" + Num(c) + ")" + alias, [&](const Bank& v) {
        N_VCompare(c, v[0], v[z]);
        return std::vector<double>{};
      });
    }
    Check("N_VAbs" + alias, [&](const Bank& v) {
      N_VAbs(v[0], v[z]);
      return std::vector<double>{};
    });
    Check("N_VInv" + alias, [&](const Bank& v) {
      N_VInv(v[0], v[z]);
      return std::vector<double>{};
    });
    Check("N_VInvTest" + alias, [&](const Bank& v) {
      const double ok = N_VInvTest(v[0], v[z]);
      const double ok_local = N_VInvTestLocal(v[3], v[z == 0 ? 3 : 4]);
      return std::vector<double>{ok, ok_local};
    });
    Check("N_VInvTest without zeros" + alias, [&](const Bank& v) {
      N_VAbs(v[0], v[0]);
      N_VAddConst(v[0], 0.25, v[0]);
      return std::vector<double>{static_cast<double>(N_VInvTest(v[0], v[z]))};
    });
  }
}

TEST_F(VectorOpsEquivalence, Reductions) {
  Check("norms, min, dot products", [](const Bank& v) {
    return std::vector<double>{N_VDotProd(v[0], v[1]),       N_VDotProd(v[2], v[2]),
                               N_VMaxNorm(v[0]),             N_VMin(v[1]),
                               N_VWrmsNorm(v[0], v[1]),      N_VWrmsNormMask(v[0], v[1], v[2]),
                               N_VWL2Norm(v[3], v[4]),       N_VL1Norm(v[5]),
                               N_VDotProdLocal(v[6], v[7]),  N_VMaxNormLocal(v[8]),
                               N_VMinLocal(v[9]),            N_VL1NormLocal(v[10]),
                               N_VWSqrSumLocal(v[11], v[12]), N_VWSqrSumMaskLocal(v[11], v[12], v[13]),
                               N_VMinQuotient(v[14], v[15]), N_VMinQuotientLocal(v[16], v[17]),
                               N_VWrmsNorm(v[18], v[18])};
  });
  Check("reductions of constant vectors", [](const Bank& v) {
    N_VConst(0.0, v[0]);  // all-zero denominators, weights and masks
    N_VConst(-3.0, v[1]);
    return std::vector<double>{N_VMinQuotient(v[1], v[0]), N_VWrmsNorm(v[1], v[0]),
                               N_VWrmsNormMask(v[1], v[1], v[0]), N_VMaxNorm(v[0]), N_VMin(v[1]),
                               N_VWL2Norm(v[0], v[1])};
  });
  Check("reductions with NaN and infinity", [](const Bank& v) {
    double* d = N_VGetArrayPointer(v[0]);
    d[0] = std::nan("");
    double* e = N_VGetArrayPointer(v[1]);
    e[v.n() - 1] = INFINITY;
    return std::vector<double>{N_VMaxNorm(v[0]), N_VMin(v[0]), N_VMaxNorm(v[1]), N_VMin(v[1]),
                               N_VMinQuotient(v[0], v[2]), N_VMinQuotient(v[1], v[2]),
                               N_VDotProd(v[0], v[1]), N_VWrmsNorm(v[1], v[2]), N_VL1Norm(v[1])};
  });
}

TEST_F(VectorOpsEquivalence, ConstrMask) {
  for (bool local : {false, true}) {
    for (int m : {2, 1}) {  // distinct mask, mask == x
      Check(std::string(local ? "N_VConstrMaskLocal" : "N_VConstrMask") + (m == 1 ? " m == x" : ""),
            [&](const Bank& v) {
              // Constraints 0, ±1, ±2 (and ±0.5: |c| <= 0.5 is no constraint), x of all signs.
              double* c = N_VGetArrayPointer(v[0]);
              for (sunindextype k = 0; k < v.n(); ++k) {
                static constexpr double kConstraint[] = {0.0, 1.0, -1.0, 2.0, -2.0, 0.5, -0.5};
                c[k] = kConstraint[k % 7];
              }
              const double ok =
                  local ? N_VConstrMaskLocal(v[0], v[1], v[m]) : N_VConstrMask(v[0], v[1], v[m]);
              N_VAbs(v[3], v[3]);
              N_VAddConst(v[3], 0.25, v[3]);  // positive: satisfies every constraint c >= 0
              N_VAbs(v[0], v[0]);
              const double ok_all = N_VConstrMask(v[0], v[3], v[4]);
              return std::vector<double>{ok, ok_all};
            });
    }
  }
}

// ---- fused operations --------------------------------------------------------

TEST_F(VectorOpsEquivalence, LinearCombination) {
  for (int nvec : kCounts) {
    for (double c0 : {1.0, -1.0, 0.5, -0.5, 0.0}) {
      for (int shift : {0, 3}) {
        // z: distinct (index 10), X[0], X[1], X[last].
        for (int z : {10, 0, 1, nvec - 1}) {
          if (z != 10 && z >= nvec) continue;
          Check("N_VLinearCombination nvec " + std::to_string(nvec) + ", c0 " + Num(c0) + ", shift " +
                    std::to_string(shift) + ", z = " + std::to_string(z),
                [&](const Bank& v) {
                  std::vector<double> c = Coefficients(c0, nvec, shift);
                  std::vector<N_Vector> X = Array(v, 0, nvec);
                  EXPECT_EQ(0, N_VLinearCombination(nvec, c.data(), X.data(), v[z]));
                  return std::vector<double>{};
                });
        }
      }
    }
  }
}

TEST_F(VectorOpsEquivalence, ScaleAddMulti) {
  // x = v[0], Y = v[1..], Z = v[20..] or Y itself, or Z[i] == Y[i] in a copy
  // of the array, or Z[0] == x (so later terms read the updated x).
  enum Mode { kDistinct, kSameArray, kCopiedArray, kZ0IsX };
  for (int nvec : kCounts) {
    for (int shift : {0, 1, 2, 5}) {
      for (Mode mode : {kDistinct, kSameArray, kCopiedArray, kZ0IsX}) {
        Check("N_VScaleAddMulti nvec " + std::to_string(nvec) + ", shift " + std::to_string(shift) +
                  ", mode " + std::to_string(mode),
              [&](const Bank& v) {
                std::vector<double> a = Coefficients(kScalars[shift], nvec, shift);
                std::vector<N_Vector> Y = Array(v, 1, nvec);
                std::vector<N_Vector> Z = mode == kCopiedArray ? Y : Array(v, 20, nvec);
                if (mode == kZ0IsX) Z[0] = v[0];
                N_Vector* z = mode == kSameArray ? Y.data() : Z.data();
                EXPECT_EQ(0, N_VScaleAddMulti(nvec, a.data(), v[0], Y.data(), z));
                return std::vector<double>{};
              });
      }
    }
  }
}

TEST_F(VectorOpsEquivalence, DotProdMulti) {
  for (int nvec : kCounts) {
    Check("N_VDotProdMulti nvec " + std::to_string(nvec), [&](const Bank& v) {
      std::vector<N_Vector> Y = Array(v, 0, nvec);  // Y[0] == x
      std::vector<double> d(static_cast<std::size_t>(nvec));
      EXPECT_EQ(0, N_VDotProdMulti(nvec, v[0], Y.data(), d.data()));
      return d;
    });
  }
}

// ---- vector-array operations -------------------------------------------------

// Output arrays for Z = f(X, Y) with X = v[0..], Y = v[10..], Z = v[20..].
enum class ArrayAlias { kDistinct, kZIsX, kZIsY, kZiIsXi, kZiIsYi, kShifted };
constexpr ArrayAlias kArrayAliases[] = {ArrayAlias::kDistinct, ArrayAlias::kZIsX,    ArrayAlias::kZIsY,
                                        ArrayAlias::kZiIsXi,   ArrayAlias::kZiIsYi, ArrayAlias::kShifted};

// Returns the Z array to pass: X or Y themselves, a copy of one, or separate
// vectors; kShifted makes Z[i] == X[i + 1] (an output that a later pair reads).
N_Vector* OutputArray(ArrayAlias alias, std::vector<N_Vector>& X, std::vector<N_Vector>& Y,
                      std::vector<N_Vector>& Z) {
  switch (alias) {
    case ArrayAlias::kZIsX: return X.data();
    case ArrayAlias::kZIsY: return Y.data();
    case ArrayAlias::kZiIsXi: Z = X; break;
    case ArrayAlias::kZiIsYi: Z = Y; break;
    case ArrayAlias::kShifted:
      for (std::size_t i = 0; i + 1 < Z.size(); ++i) Z[i] = X[i + 1];
      break;
    case ArrayAlias::kDistinct: break;
  }
  return Z.data();
}

TEST_F(VectorOpsEquivalence, LinearSumVectorArray) {
  for (int nvec : kCounts) {
    for (double a : kScalars) {
      for (double b : kScalars) {
        for (ArrayAlias alias : kArrayAliases) {
          Check("N_VLinearSumVectorArray nvec " + std::to_string(nvec) + " (" + Num(a) + ", " + Num(b) +
                    ") alias " + std::to_string(static_cast<int>(alias)),
                [&](const Bank& v) {
                  std::vector<N_Vector> X = Array(v, 0, nvec), Y = Array(v, 10, nvec), Z = Array(v, 20, nvec);
                  N_Vector* z = OutputArray(alias, X, Y, Z);
                  EXPECT_EQ(0, N_VLinearSumVectorArray(nvec, a, X.data(), b, Y.data(), z));
                  return std::vector<double>{};
                });
        }
      }
    }
  }
}

TEST_F(VectorOpsEquivalence, ScaleAndConstVectorArray) {
  for (int nvec : kCounts) {
    for (int shift : {0, 1, 2, 4}) {
      for (ArrayAlias alias :
           {ArrayAlias::kDistinct, ArrayAlias::kZIsX, ArrayAlias::kZiIsXi, ArrayAlias::kShifted}) {
        Check("N_VScaleVectorArray nvec " + std::to_string(nvec) + ", shift " + std::to_string(shift) +
                  ", alias " + std::to_string(static_cast<int>(alias)),
              [&](const Bank& v) {
                std::vector<double> c = Coefficients(kScalars[shift], nvec, shift);
                std::vector<N_Vector> X = Array(v, 0, nvec), Y = Array(v, 10, nvec), Z = Array(v, 20, nvec);
                N_Vector* z = OutputArray(alias, X, Y, Z);
                EXPECT_EQ(0, N_VScaleVectorArray(nvec, c.data(), X.data(), z));
                return std::vector<double>{};
              });
      }
      Check("N_VConstVectorArray nvec " + std::to_string(nvec), [&](const Bank& v) {
        std::vector<N_Vector> Z = Array(v, 0, nvec);
        EXPECT_EQ(0, N_VConstVectorArray(nvec, kScalars[shift], Z.data()));
        return std::vector<double>{};
      });
    }
  }
}

TEST_F(VectorOpsEquivalence, WrmsNormVectorArrays) {
  for (int nvec : kCounts) {
    for (bool w_is_x : {false, true}) {
      Check("N_VWrmsNorm(Mask)VectorArray nvec " + std::to_string(nvec) + (w_is_x ? ", W == X" : ""),
            [&](const Bank& v) {
              std::vector<N_Vector> X = Array(v, 0, nvec), W = w_is_x ? X : Array(v, 10, nvec);
              std::vector<double> nrm(static_cast<std::size_t>(2 * nvec));
              EXPECT_EQ(0, N_VWrmsNormVectorArray(nvec, X.data(), W.data(), nrm.data()));
              EXPECT_EQ(0, N_VWrmsNormMaskVectorArray(nvec, X.data(), W.data(), v[30], nrm.data() + nvec));
              return nrm;
            });
    }
  }
}

TEST_F(VectorOpsEquivalence, ScaleAddMultiVectorArray) {
  // X = v[0..nvec), Y[j] = v[5 + 5j ..), Z[j] = v[30 + 5j ..) or Y itself.
  enum Mode { kDistinct, kSameArray, kCopiedArrays, kZIsX };
  for (int nvec : kCounts) {
    for (int nsum : kCounts) {
      for (Mode mode : {kDistinct, kSameArray, kCopiedArrays, kZIsX}) {
        Check("N_VScaleAddMultiVectorArray nvec " + std::to_string(nvec) + ", nsum " + std::to_string(nsum) +
                  ", mode " + std::to_string(mode),
              [&](const Bank& v) {
                std::vector<double> a = Coefficients(kScalars[nsum], nsum, nvec);
                std::vector<N_Vector> X = Array(v, 0, nvec);
                std::vector<std::vector<N_Vector>> Ys, Zs;
                for (int j = 0; j < nsum; ++j) {
                  Ys.push_back(Array(v, 5 + 5 * j, nvec));
                  Zs.push_back(mode == kCopiedArrays ? Ys.back() : Array(v, 30 + 5 * j, nvec));
                }
                if (mode == kZIsX) Zs[0][0] = X[0];  // a later sum reads the updated X[0]
                std::vector<N_Vector*> Y, Z;
                for (int j = 0; j < nsum; ++j) {
                  Y.push_back(Ys[static_cast<std::size_t>(j)].data());
                  Z.push_back(Zs[static_cast<std::size_t>(j)].data());
                }
                N_Vector** z = mode == kSameArray ? Y.data() : Z.data();
                EXPECT_EQ(0, N_VScaleAddMultiVectorArray(nvec, nsum, a.data(), X.data(), Y.data(), z));
                return std::vector<double>{};
              });
      }
    }
  }
}

TEST_F(VectorOpsEquivalence, LinearCombinationVectorArray) {
  // X[j] = v[5j ..), Z = v[40 ..) or X[0] itself or a copy of it.
  enum Mode { kDistinct, kZIsX0, kZiIsX0i, kZiIsX1i };
  for (int nvec : kCounts) {
    for (int nsum : kCounts) {
      for (double c0 : {1.0, -1.0, 2.5}) {
        for (Mode mode : {kDistinct, kZIsX0, kZiIsX0i, kZiIsX1i}) {
          if (mode == kZiIsX1i && nsum < 2) continue;
          Check("N_VLinearCombinationVectorArray nvec " + std::to_string(nvec) + ", nsum " +
                    std::to_string(nsum) + ", c0 " + Num(c0) + ", mode " + std::to_string(mode),
                [&](const Bank& v) {
                  std::vector<double> c = Coefficients(c0, nsum, nvec);
                  std::vector<std::vector<N_Vector>> Xs;
                  for (int j = 0; j < nsum; ++j) Xs.push_back(Array(v, 5 * j, nvec));
                  std::vector<N_Vector*> X;
                  for (auto& row : Xs) X.push_back(row.data());
                  std::vector<N_Vector> Z = Array(v, 40, nvec);
                  if (mode == kZiIsX0i) Z = Xs[0];
                  if (mode == kZiIsX1i) Z = Xs[1];
                  N_Vector* z = mode == kZIsX0 ? X[0] : Z.data();
                  EXPECT_EQ(0, N_VLinearCombinationVectorArray(nvec, nsum, c.data(), X.data(), z));
                  return std::vector<double>{};
                });
        }
      }
    }
  }
}

// ---- installation, clones, rejection, allocation ------------------------------

TEST(CompiledVectorOps, ClonesCarryTheOps) {
  Context c;
  N_Vector v = N_VNew_Serial(7, c.ctx);
  EXPECT_FALSE(HasCompiledVectorOps(v));
  UseCompiledVectorOps(v);
  UseCompiledVectorOps(v);  // idempotent
  EXPECT_TRUE(HasCompiledVectorOps(v));
  EXPECT_EQ(N_VGetVectorID(v), SUNDIALS_NVEC_SERIAL);
  N_Vector w = N_VClone(v);
  N_Vector e = N_VCloneEmpty(v);
  N_Vector* arr = N_VCloneVectorArray(3, v);
  EXPECT_TRUE(HasCompiledVectorOps(w));
  EXPECT_TRUE(HasCompiledVectorOps(e));
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(HasCompiledVectorOps(arr[i]));
  // Every op pointer is copied, and the clone/destroy ones are still the stock serial ones.
  EXPECT_EQ(0, std::memcmp(v->ops, w->ops, sizeof(*v->ops)));
  EXPECT_EQ(v->ops->nvclone, N_VClone_Serial);
  EXPECT_EQ(v->ops->nvdestroy, N_VDestroy_Serial);
  EXPECT_EQ(N_VGetLength(w), 7);
  N_VDestroyVectorArray(arr, 3);
  N_VDestroy(e);
  N_VDestroy(w);
  N_VDestroy(v);
}

N_Vector_ID CustomId(N_Vector) { return SUNDIALS_NVEC_CUSTOM; }

TEST(CompiledVectorOps, RejectsNonSerialVectors) {
  Context c;
  auto message_of = [](N_Vector v) -> std::string {
    try {
      UseCompiledVectorOps(v);
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(message_of(nullptr).find("UseCompiledVectorOps: expected a serial N_Vector"), std::string::npos)
      << message_of(nullptr);
  N_Vector empty = N_VNewEmpty(c.ctx);  // no operations at all
  EXPECT_NE(message_of(empty).find("got vector id none"), std::string::npos) << message_of(empty);
  empty->ops->nvgetvectorid = CustomId;
  const std::string custom = message_of(empty);
  EXPECT_NE(custom.find("expected a serial N_Vector (SUNDIALS_NVEC_SERIAL = " +
                        std::to_string(static_cast<int>(SUNDIALS_NVEC_SERIAL)) + "), got vector id " +
                        std::to_string(static_cast<int>(SUNDIALS_NVEC_CUSTOM))),
            std::string::npos)
      << custom;
  EXPECT_EQ(empty->ops->nvlinearsum, nullptr);  // unchanged
  EXPECT_FALSE(HasCompiledVectorOps(empty));
  N_VFreeEmpty(empty);
}

TEST(CompiledVectorOps, DoNotAllocate) {
  Context c;
  Bank b(c.ctx, 25, true);
  b.Fill(7);
  std::vector<N_Vector> X = Array(b, 0, 5), Y = Array(b, 10, 5), Z = Array(b, 20, 5);
  std::vector<N_Vector*> YY{Y.data(), Z.data()}, ZZ{Z.data(), Y.data()};
  std::vector<double> coef{0.5, -1.0, 2.0, 1.0, 0.25}, out(10);
  double sink = 0.0;
  const long allocations = test::CountAllocations([&] {
    N_VLinearSum(0.3, b[0], -0.7, b[1], b[2]);
    N_VConst(1.0, b[3]);
    N_VProd(b[0], b[1], b[4]);
    N_VDiv(b[0], b[3], b[5]);
    N_VScale(2.0, b[0], b[6]);
    N_VAbs(b[0], b[7]);
    N_VInv(b[3], b[8]);
    N_VAddConst(b[0], 1.5, b[9]);
    N_VCompare(0.5, b[0], b[30]);
    sink += N_VDotProd(b[0], b[1]) + N_VMaxNorm(b[0]) + N_VWrmsNorm(b[0], b[1]) +
            N_VWrmsNormMask(b[0], b[1], b[2]) + N_VMin(b[0]) + N_VWL2Norm(b[0], b[1]) + N_VL1Norm(b[0]) +
            N_VInvTest(b[0], b[31]) + N_VConstrMask(b[32], b[0], b[33]) + N_VMinQuotient(b[0], b[1]) +
            N_VWSqrSumLocal(b[0], b[1]) + N_VWSqrSumMaskLocal(b[0], b[1], b[2]);
    N_VLinearCombination(5, coef.data(), X.data(), b[40]);
    N_VScaleAddMulti(5, coef.data(), b[0], Y.data(), Z.data());
    N_VDotProdMulti(5, b[0], Y.data(), out.data());
    N_VLinearSumVectorArray(5, 0.5, X.data(), 2.0, Y.data(), Z.data());
    N_VScaleVectorArray(5, coef.data(), X.data(), Z.data());
    N_VConstVectorArray(5, 0.0, Z.data());
    N_VWrmsNormVectorArray(5, X.data(), Y.data(), out.data());
    N_VWrmsNormMaskVectorArray(5, X.data(), Y.data(), b[2], out.data());
    N_VScaleAddMultiVectorArray(5, 2, coef.data(), X.data(), YY.data(), ZZ.data());
    N_VLinearCombinationVectorArray(5, 2, coef.data(), YY.data(), X.data());
  });
  EXPECT_EQ(allocations, 0);
  (void)sink;  // the calls go through function pointers: nothing to optimize away
}

// ---- end to end: the integrators ----------------------------------------------

// y' = B y with B = V diag(lambda) V^-1 (lambda = -0.2, -100, -1e4: stiff)
// and a coupling V, so y(t) = V diag(exp(lambda t)) V^-1 y(0).
struct Problem {
  Problem() {
    V << 1.0, 0.5, -0.25, 0.2, 1.0, 0.5, -0.3, 0.1, 1.0;
    lambda << -0.2, -100.0, -1.0e4;
    B = V * lambda.asDiagonal() * V.inverse();
    y0 << 1.0, -0.5, 2.0;
  }
  Eigen::Vector3d Exact(double t) const {
    return V * (lambda * t).array().exp().matrix().asDiagonal() * V.inverse() * y0;
  }
  static int Rhs(double, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Problem*>(user);
    if (self->compiled && !(HasCompiledVectorOps(y) && HasCompiledVectorOps(ydot))) self->missing_ops = true;
    Eigen::Map<Eigen::Vector3d>(N_VGetArrayPointer(ydot)) =
        self->B * Eigen::Map<const Eigen::Vector3d>(N_VGetArrayPointer(y));
    return 0;
  }
  Eigen::Matrix3d V, B;
  Eigen::Vector3d lambda, y0;
  bool compiled{false};
  bool missing_ops{false};
};

// What a run produced: the counters and every output's bits.
struct Run {
  std::vector<long> counters;
  std::vector<double> outputs;
};

enum class Integrator { kCvodeBdf, kArkodeDirk };

Run Integrate(Integrator which, bool compiled) {
  Context c;
  Problem problem;
  problem.compiled = compiled;
  N_Vector y = N_VNew_Serial(3, c.ctx), abstol = N_VNew_Serial(3, c.ctx), dky = N_VNew_Serial(3, c.ctx);
  if (compiled) {
    for (N_Vector v : {y, abstol, dky}) UseCompiledVectorOps(v);
  }
  for (int i = 0; i < 3; ++i) NV_Ith_S(y, i) = problem.y0[i];
  N_VConst(1e-10, abstol);
  SUNMatrix A = SUNDenseMatrix(3, 3, c.ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, c.ctx);
  Run run;
  void* mem = nullptr;
  auto output = [&](double t) {
    for (int i = 0; i < 3; ++i) run.outputs.push_back(NV_Ith_S(y, i));
    for (int i = 0; i < 3; ++i) run.outputs.push_back(NV_Ith_S(dky, i));
    const Eigen::Vector3d exact = problem.Exact(t);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(NV_Ith_S(y, i), exact[i], 1e-6) << "t = " << t;
  };
  if (which == Integrator::kCvodeBdf) {
    mem = CVodeCreate(CV_BDF, c.ctx);
    EXPECT_EQ(CVodeInit(mem, Problem::Rhs, 0.0, y), CV_SUCCESS);
    EXPECT_EQ(CVodeSVtolerances(mem, 1e-8, abstol), CV_SUCCESS);
    EXPECT_EQ(CVodeSetUserData(mem, &problem), CV_SUCCESS);
    EXPECT_EQ(CVodeSetLinearSolver(mem, LS, A), CV_SUCCESS);
    for (int k = 1; k <= 20; ++k) {
      double t = 0.0;
      EXPECT_EQ(CVode(mem, 0.5 * k, y, &t, CV_NORMAL), CV_SUCCESS);
      EXPECT_EQ(CVodeGetDky(mem, t, 1, dky), CV_SUCCESS);
      output(t);
    }
    long nst = 0, nfe = 0, nni = 0, ncfn = 0, netf = 0, nsetups = 0, nje = 0;
    CVodeGetNumSteps(mem, &nst);
    CVodeGetNumRhsEvals(mem, &nfe);
    CVodeGetNumNonlinSolvIters(mem, &nni);
    CVodeGetNumNonlinSolvConvFails(mem, &ncfn);
    CVodeGetNumErrTestFails(mem, &netf);
    CVodeGetNumLinSolvSetups(mem, &nsetups);
    CVodeGetNumJacEvals(mem, &nje);
    run.counters = {nst, nfe, nni, ncfn, netf, nsetups, nje};
    CVodeFree(&mem);
  } else {
    mem = ARKStepCreate(nullptr, Problem::Rhs, 0.0, y, c.ctx);
    EXPECT_EQ(ARKStepSVtolerances(mem, 1e-8, abstol), ARK_SUCCESS);
    EXPECT_EQ(ARKStepSetUserData(mem, &problem), ARK_SUCCESS);
    EXPECT_EQ(ARKStepSetLinearSolver(mem, LS, A), ARK_SUCCESS);
    EXPECT_EQ(ARKStepSetMaxNumSteps(mem, 5000), ARK_SUCCESS);  // the stiff transient takes > 500 in [0, 0.5]
    for (int k = 1; k <= 20; ++k) {
      double t = 0.0;
      EXPECT_EQ(ARKStepEvolve(mem, 0.5 * k, y, &t, ARK_NORMAL), ARK_SUCCESS);
      EXPECT_EQ(ARKStepGetDky(mem, t, 1, dky), ARK_SUCCESS);
      output(t);
    }
    long nst = 0, nfe = 0, nfi = 0, nni = 0, ncfn = 0, netf = 0, nsetups = 0;
    ARKStepGetNumSteps(mem, &nst);
    ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
    ARKStepGetNumNonlinSolvIters(mem, &nni);
    ARKStepGetNumNonlinSolvConvFails(mem, &ncfn);
    ARKStepGetNumErrTestFails(mem, &netf);
    ARKStepGetNumLinSolvSetups(mem, &nsetups);
    run.counters = {nst, nfe, nfi, nni, ncfn, netf, nsetups};
    ARKStepFree(&mem);
  }
  EXPECT_FALSE(problem.missing_ops) << "a vector the integrator passed to the RHS lacks the compiled ops";
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(dky);
  N_VDestroy(abstol);
  N_VDestroy(y);
  return run;
}

void ExpectSameRun(Integrator which) {
  const Run stock = Integrate(which, false);
  const Run compiled = Integrate(which, true);
  EXPECT_GT(stock.counters[0], 20);  // a real run, not one step
  EXPECT_EQ(stock.counters, compiled.counters);
  ASSERT_EQ(stock.outputs.size(), compiled.outputs.size());
  EXPECT_EQ(0, std::memcmp(stock.outputs.data(), compiled.outputs.data(),
                           stock.outputs.size() * sizeof(double)));
}

TEST(CompiledVectorOps, CvodeBdfRunIsBitIdentical) { ExpectSameRun(Integrator::kCvodeBdf); }
TEST(CompiledVectorOps, ArkodeDirkRunIsBitIdentical) { ExpectSameRun(Integrator::kArkodeDirk); }

}  // namespace
}  // namespace blockwork::simtest
