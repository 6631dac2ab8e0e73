// Compiled serial N_Vector operations, bit-identical to the stock ones (see the header).
//
// Each function below repeats, case for case and expression for expression,
// what SUNDIALS 6.4 does for a default serial vector (nvector_serial.c for the
// standard ops, the fallbacks in sundials_nvector.c for the fused and array
// ops). Plain loops over the raw arrays: the compiler may vectorize the
// element-wise ones (same result per element), but not the reductions (no
// reassociation without -ffast-math), so sums keep the stock index order.
// No __restrict: the stock loops are well defined for overlapping data and so
// must these be.

#include <blockwork/framework/sundials/compiled_vector_ops.h>

#include <blockwork/framework/types.h>

#include <nvector/nvector_serial.h>

#include <cmath>
#include <string>

// Contracting a * x + y into an FMA would round differently from Debian's
// library (built for baseline x86-64, no FMA): CMakeLists.txt compiles this
// file with -ffp-contract=off, which matters on FMA targets (-march=native).

namespace blockwork {

namespace {

constexpr realtype kZero = 0.0;
constexpr realtype kHalf = 0.5;
constexpr realtype kOne = 1.0;
constexpr realtype kOnePt5 = 1.5;

inline sunindextype Len(N_Vector v) { return NV_LENGTH_S(v); }
inline realtype* Data(N_Vector v) { return NV_DATA_S(v); }
// SUNRsqrt: zero for a non-positive argument.
inline realtype Sqrt(realtype x) { return x <= kZero ? kZero : std::sqrt(x); }

// ---- element-wise kernels (the serial module's private special cases) ------

void Copy(N_Vector x, N_Vector z) {  // z = x
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
}
void Sum(N_Vector x, N_Vector y, N_Vector z) {  // z = x + y
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
}
void Diff(N_Vector x, N_Vector y, N_Vector z) {  // z = x - y
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
}
void Neg(N_Vector x, N_Vector z) {  // z = -x (flips the sign bit, unlike -1 * x for a NaN)
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
}
void ScaleSum(realtype c, N_Vector x, N_Vector y, N_Vector z) {  // z = c (x + y)
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * (xd[i] + yd[i]);
}
void ScaleDiff(realtype c, N_Vector x, N_Vector y, N_Vector z) {  // z = c (x - y)
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * (xd[i] - yd[i]);
}
void Lin1(realtype a, N_Vector x, N_Vector y, N_Vector z) {  // z = a x + y
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + yd[i];
}
void Lin2(realtype a, N_Vector x, N_Vector y, N_Vector z) {  // z = a x - y
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) - yd[i];
}
void Axpy(realtype a, N_Vector x, N_Vector y) {  // y += a x
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* yd = Data(y);
  if (a == kOne) {
    for (sunindextype i = 0; i < n; ++i) yd[i] += xd[i];
  } else if (a == -kOne) {
    for (sunindextype i = 0; i < n; ++i) yd[i] -= xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) yd[i] += a * xd[i];
  }
}
void ScaleBy(realtype a, N_Vector x) {  // x *= a
  const sunindextype n = Len(x);
  realtype* xd = Data(x);
  for (sunindextype i = 0; i < n; ++i) xd[i] *= a;
}

// ---- standard operations -------------------------------------------------

// z = a x + b y, through the same special cases, tested in the same order, as
// N_VLinearSum_Serial (they are not all exact rewrites of a x + b y).
void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  if (b == kOne && z == y) return Axpy(a, x, y);
  if (a == kOne && z == x) return Axpy(b, y, x);
  if (a == kOne && b == kOne) return Sum(x, y, z);
  if (a == kOne && b == -kOne) return Diff(x, y, z);
  if (a == -kOne && b == kOne) return Diff(y, x, z);
  if (a == kOne) return Lin1(b, y, x, z);
  if (b == kOne) return Lin1(a, x, y, z);
  if (a == -kOne) return Lin2(b, y, x, z);
  if (b == -kOne) return Lin2(a, x, y, z);
  if (a == b) return ScaleSum(a, x, y, z);
  if (a == -b) return ScaleDiff(a, x, y, z);
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void Const(realtype c, N_Vector z) {
  const sunindextype n = Len(z);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void Scale(realtype c, N_Vector x, N_Vector z) {
  if (z == x) return ScaleBy(c, x);
  if (c == kOne) return Copy(x, z);
  if (c == -kOne) return Neg(x, z);
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void Abs(N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = kOne / xd[i];
}

void AddConst(N_Vector x, realtype b, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

realtype DotProd(N_Vector x, N_Vector y) {
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *yd = Data(y);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

// A NaN entry never compares greater, so it is skipped, as in the stock loop.
realtype MaxNorm(N_Vector x) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype max = kZero;
  for (sunindextype i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

realtype WSqrSumLocal(N_Vector x, N_Vector w) {
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *wd = Data(w);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; ++i) {
    const realtype prod = xd[i] * wd[i];
    sum += prod * prod;
  }
  return sum;
}

realtype WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id) {
  const sunindextype n = Len(x);
  const realtype *xd = Data(x), *wd = Data(w), *idd = Data(id);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; ++i) {
    if (idd[i] > kZero) {
      const realtype prod = xd[i] * wd[i];
      sum += prod * prod;
    }
  }
  return sum;
}

realtype WrmsNorm(N_Vector x, N_Vector w) {
  return Sqrt(WSqrSumLocal(x, w) / static_cast<realtype>(Len(x)));
}

realtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return Sqrt(WSqrSumMaskLocal(x, w, id) / static_cast<realtype>(Len(x)));
}

// The stock loop reads x[0] unconditionally; an empty vector (never made by
// the integrators) gets the neutral element instead of a null dereference.
realtype Min(N_Vector x) {
  const sunindextype n = Len(x);
  if (n <= 0) return BIG_REAL;
  const realtype* xd = Data(x);
  realtype min = xd[0];
  for (sunindextype i = 1; i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

realtype WL2Norm(N_Vector x, N_Vector w) { return Sqrt(WSqrSumLocal(x, w)); }

realtype L1Norm(N_Vector x) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype sum = kZero;
  for (sunindextype i = 0; i < n; ++i) sum += std::fabs(xd[i]);
  return sum;
}

void Compare(realtype c, N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = (std::fabs(xd[i]) >= c) ? kOne : kZero;
}

// z = 1 / x where x != 0 (other entries of z untouched); false if any x == 0.
booleantype InvTest(N_Vector x, N_Vector z) {
  const sunindextype n = Len(x);
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  booleantype no_zero_found = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == kZero) {
      no_zero_found = SUNFALSE;
    } else {
      zd[i] = kOne / xd[i];
    }
  }
  return no_zero_found;
}

// m = 1 where x violates the constraint c (|c| = 2: x > 0, |c| = 1: x >= 0
// with the sign of c), else 0; false if any is violated.
booleantype ConstrMask(N_Vector c, N_Vector x, N_Vector m) {
  const sunindextype n = Len(x);
  const realtype *cd = Data(c), *xd = Data(x);
  realtype* md = Data(m);
  realtype temp = kZero;
  for (sunindextype i = 0; i < n; ++i) {
    md[i] = kZero;
    if (cd[i] == kZero) continue;
    const bool violated = (std::fabs(cd[i]) > kOnePt5 && xd[i] * cd[i] <= kZero) ||
                          (std::fabs(cd[i]) > kHalf && xd[i] * cd[i] < kZero);
    if (violated) temp = md[i] = kOne;
  }
  return (temp == kOne) ? SUNFALSE : SUNTRUE;
}

// min over denom != 0 of num / denom (BIG_REAL if none), with SUNMIN's
// `a < b ? a : b`, so a NaN quotient replaces the running minimum.
realtype MinQuotient(N_Vector num, N_Vector denom) {
  const sunindextype n = Len(num);
  const realtype *nd = Data(num), *dd = Data(denom);
  bool not_even_once = true;
  realtype min = BIG_REAL;
  for (sunindextype i = 0; i < n; ++i) {
    if (dd[i] == kZero) continue;
    const realtype q = nd[i] / dd[i];
    if (!not_even_once) {
      min = (min < q) ? min : q;
    } else {
      min = q;
      not_even_once = false;
    }
  }
  return min;
}

// ---- fused and vector-array operations -------------------------------------
// Each is the fallback sequence of sundials_nvector.c for a vector whose
// fused/array ops are NULL, on the compiled standard ops above. Aliasing
// between inputs and outputs therefore behaves as in that sequence (e.g. an
// output that is also a later input is read after it was written).

int LinearCombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  Scale(c[0], X[0], z);
  for (int i = 1; i < nvec; ++i) LinearSum(c[i], X[i], kOne, z, z);
  return 0;
}

int ScaleAddMulti(int nvec, realtype* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) LinearSum(a[i], x, kOne, Y[i], Z[i]);
  return 0;
}

int DotProdMulti(int nvec, N_Vector x, N_Vector* Y, realtype* dotprods) {
  for (int i = 0; i < nvec; ++i) dotprods[i] = DotProd(x, Y[i]);
  return 0;
}

int LinearSumVectorArray(int nvec, realtype a, N_Vector* X, realtype b, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) LinearSum(a, X[i], b, Y[i], Z[i]);
  return 0;
}

int ScaleVectorArray(int nvec, realtype* c, N_Vector* X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) Scale(c[i], X[i], Z[i]);
  return 0;
}

int ConstVectorArray(int nvec, realtype c, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) Const(c, Z[i]);
  return 0;
}

int WrmsNormVectorArray(int nvec, N_Vector* X, N_Vector* W, realtype* nrm) {
  for (int i = 0; i < nvec; ++i) nrm[i] = WrmsNorm(X[i], W[i]);
  return 0;
}

int WrmsNormMaskVectorArray(int nvec, N_Vector* X, N_Vector* W, N_Vector id, realtype* nrm) {
  for (int i = 0; i < nvec; ++i) nrm[i] = WrmsNormMask(X[i], W[i], id);
  return 0;
}

// The generic wrapper, with the fused scaleaddmulti set but not this one,
// would malloc two arrays per call; with both NULL it runs this loop.
int ScaleAddMultiVectorArray(int nvec, int nsum, realtype* a, N_Vector* X, N_Vector** Y, N_Vector** Z) {
  for (int i = 0; i < nvec; ++i) {
    for (int j = 0; j < nsum; ++j) LinearSum(a[j], X[i], kOne, Y[j][i], Z[j][i]);
  }
  return 0;
}

int LinearCombinationVectorArray(int nvec, int nsum, realtype* c, N_Vector** X, N_Vector* Z) {
  for (int i = 0; i < nvec; ++i) {
    Scale(c[0], X[0][i], Z[i]);
    for (int j = 1; j < nsum; ++j) LinearSum(c[j], X[j][i], kOne, Z[i], Z[i]);
  }
  return 0;
}

}  // namespace

void UseCompiledVectorOps(N_Vector v) {
  if (v == nullptr || v->ops == nullptr) {
    throw Error("UseCompiledVectorOps: expected a serial N_Vector (SUNDIALS_NVEC_SERIAL), got a null vector");
  }
  if (v->ops->nvgetvectorid == nullptr || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) {
    const std::string id =
        v->ops->nvgetvectorid == nullptr ? "none" : std::to_string(static_cast<int>(N_VGetVectorID(v)));
    throw Error("UseCompiledVectorOps: expected a serial N_Vector (SUNDIALS_NVEC_SERIAL = " +
                std::to_string(static_cast<int>(SUNDIALS_NVEC_SERIAL)) + "), got vector id " + id);
  }
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvdotprod = DotProd;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwrmsnormmask = WrmsNormMask;
  ops->nvmin = Min;
  ops->nvwl2norm = WL2Norm;
  ops->nvl1norm = L1Norm;
  ops->nvcompare = Compare;
  ops->nvinvtest = InvTest;
  ops->nvconstrmask = ConstrMask;
  ops->nvminquotient = MinQuotient;

  ops->nvdotprodlocal = DotProd;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvminlocal = Min;
  ops->nvl1normlocal = L1Norm;
  ops->nvinvtestlocal = InvTest;
  ops->nvconstrmasklocal = ConstrMask;
  ops->nvminquotientlocal = MinQuotient;
  ops->nvwsqrsumlocal = WSqrSumLocal;
  ops->nvwsqrsummasklocal = WSqrSumMaskLocal;

  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvdotprodmulti = DotProdMulti;

  ops->nvlinearsumvectorarray = LinearSumVectorArray;
  ops->nvscalevectorarray = ScaleVectorArray;
  ops->nvconstvectorarray = ConstVectorArray;
  ops->nvwrmsnormvectorarray = WrmsNormVectorArray;
  ops->nvwrmsnormmaskvectorarray = WrmsNormMaskVectorArray;
  ops->nvscaleaddmultivectorarray = ScaleAddMultiVectorArray;
  ops->nvlinearcombinationvectorarray = LinearCombinationVectorArray;
}

bool HasCompiledVectorOps(N_Vector v) {
  return v != nullptr && v->ops != nullptr && v->ops->nvlinearsum == LinearSum &&
         v->ops->nvlinearcombination == LinearCombination;
}

}  // namespace blockwork
