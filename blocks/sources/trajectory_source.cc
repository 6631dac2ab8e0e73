#include <blockwork/blocks/sources/trajectory_source.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <algorithm>
#include <cmath>

namespace blockwork {

namespace {
const char kKind[] = "TrajectorySource";

// Solves T X^T = B^T for a tridiagonal T (sub-, main and superdiagonal `dl`,
// `d`, `du`; N = d.size() >= 2) in place: column i of `b` is the right-hand
// side of row i. Gaussian elimination with partial pivoting, as LAPACK's
// dgtsv (`dl` becomes U's second superdiagonal). False if T is singular.
bool SolveTridiagonal(std::vector<double> dl, std::vector<double> d, std::vector<double> du, Matrix& b) {
  const int n = static_cast<int>(d.size());
  for (int i = 0; i + 1 < n; ++i) {
    if (std::abs(d[i]) >= std::abs(dl[i])) {  // no row interchange
      if (d[i] == 0.0) return false;
      const double fact = dl[i] / d[i];
      d[i + 1] -= fact * du[i];
      b.col(i + 1) -= fact * b.col(i);
      dl[i] = 0.0;
    } else {  // interchange rows i and i + 1
      const double fact = d[i] / dl[i];
      d[i] = dl[i];
      const double temp = d[i + 1];
      d[i + 1] = du[i] - fact * temp;
      if (i + 2 < n) {
        dl[i] = du[i + 1];
        du[i + 1] = -fact * dl[i];
      }
      du[i] = temp;
      b.col(i).swap(b.col(i + 1));
      b.col(i + 1) -= fact * b.col(i);
    }
  }
  if (d[n - 1] == 0.0) return false;
  b.col(n - 1) /= d[n - 1];
  b.col(n - 2) = (b.col(n - 2) - du[n - 2] * b.col(n - 1)) / d[n - 2];
  for (int i = n - 3; i >= 0; --i) b.col(i) = (b.col(i) - du[i] * b.col(i + 1) - dl[i] * b.col(i + 2)) / d[i];
  return true;
}

double Sign(double x) { return (x > 0.0) - (x < 0.0); }

// PCHIP's end slope from the end interval h1 (secant del1) and its neighbour h2 (del2).
double PchipEnd(double h1, double h2, double del1, double del2) {
  const double d = ((2.0 * h1 + h2) * del1 - h1 * del2) / (h1 + h2);
  if (Sign(d) != Sign(del1)) return 0.0;
  if (Sign(del1) != Sign(del2) && std::abs(d) > std::abs(3.0 * del1)) return 3.0 * del1;
  return d;
}
}  // namespace

const char* TrajectorySource::to_string(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kLinear: return "linear";
    case Interpolation::kCubic: return "cubic";
    case Interpolation::kPchip: return "pchip";
  }
  return "unknown";
}

const char* TrajectorySource::to_string(EndCondition end_condition) {
  switch (end_condition) {
    case EndCondition::kNotAKnot: return "not_a_knot";
    case EndCondition::kClamped: return "clamped";
    case EndCondition::kNatural: return "natural";
  }
  return "unknown";
}

TrajectorySource::TrajectorySource(const Vector& knots, const Matrix& values, std::string name)
    : TrajectorySource(knots, values, Options{}, std::move(name)) {}

TrajectorySource::TrajectorySource(const Vector& knots, const Matrix& values, Options options, std::string name)
    : LeafSystem(std::move(name)), knots_(knots.data(), knots.data() + knots.size()), values_(values),
      options_(std::move(options)) {
  const std::string& me = this->name();
  const long count = static_cast<long>(knots.size());
  if (count < 2) {
    block_checks::Throw(kKind, me, "knots", count == 0 ? "empty" : block_checks::FormatVector(knots),
                        "at least 2 knots");
  }
  if (count > limits::kMaxVectorSize) {
    block_checks::Throw(kKind, me, "knots", "of size " + std::to_string(count),
                        "at most " + std::to_string(limits::kMaxVectorSize) + " knots (limits::kMaxVectorSize)");
  }
  block_checks::CheckFinite(kKind, me, "knots", knots);
  for (long j = 0; j + 1 < count; ++j) {
    if (!(knots[j + 1] > knots[j])) {
      block_checks::Throw(kKind, me, "knots", block_checks::FormatVector(knots),
                          "strictly increasing times, but knots[" + std::to_string(j + 1) +
                              "] = " + block_checks::FormatDouble(knots[j + 1]) + " <= knots[" + std::to_string(j) +
                              "] = " + block_checks::FormatDouble(knots[j]));
    }
  }
  const std::string shape = std::to_string(values_.rows()) + " x " + std::to_string(values_.cols());
  if (values_.rows() == 0 || values_.cols() != count) {
    block_checks::Throw(kKind, me, "values", "of shape " + shape,
                        "n x " + std::to_string(count) + ": one column per knot, one row per output entry (n >= 1)");
  }
  if (values_.rows() > limits::kMaxVectorSize) {
    block_checks::Throw(kKind, me, "values", "of shape " + shape,
                        "at most " + std::to_string(limits::kMaxVectorSize) + " rows (limits::kMaxVectorSize)");
  }
  block_checks::CheckFinite(kKind, me, "values", Eigen::Map<const Vector>(values_.data(), values_.size()));
  const int n = size();
  const bool clamped =
      options_.interpolation == Interpolation::kCubic && options_.end_condition == EndCondition::kClamped;
  if (options_.interpolation != Interpolation::kCubic && options_.end_condition != EndCondition::kNotAKnot) {
    block_checks::Throw(kKind, me, "end_condition", to_string(options_.end_condition),
                        std::string("no end condition for interpolation '") + to_string(options_.interpolation) +
                            "' (only 'cubic' has one)");
  }
  for (const auto& [param, slope] : {std::pair<const char*, const Vector*>{"start_slope", &options_.start_slope},
                                     std::pair<const char*, const Vector*>{"end_slope", &options_.end_slope}}) {
    if (clamped) {
      if (slope->size() == 0) {
        block_checks::Throw(kKind, me, param, "missing",
                            std::to_string(n) + " slopes (one per output entry) for the clamped cubic");
      }
      block_checks::CheckVectorSize(kKind, me, param, *slope, n);
      block_checks::CheckFinite(kKind, me, param, *slope);
    } else if (slope->size() != 0) {
      block_checks::Throw(kKind, me, param, "given",
                          "no end slopes unless interpolation is 'cubic' with end_condition 'clamped'");
    }
  }

  ComputeSlopes();
  const int m = static_cast<int>(count) - 1;
  c1_.resize(n, m);
  c2_.resize(n, m);
  c3_.resize(n, m);
  for (int j = 0; j < m; ++j) {
    const double h = knots_[j + 1] - knots_[j];
    const Vector secant = (values_.col(j + 1) - values_.col(j)) / h;
    if (options_.interpolation == Interpolation::kLinear) {
      c1_.col(j) = secant;
      c2_.col(j).setZero();
      c3_.col(j).setZero();
    } else {  // the cubic Hermite piece with the knot slopes
      c1_.col(j) = slopes_.col(j);
      c2_.col(j) = (3.0 * secant - 2.0 * slopes_.col(j) - slopes_.col(j + 1)) / h;
      c3_.col(j) = (slopes_.col(j) + slopes_.col(j + 1) - 2.0 * secant) / (h * h);
    }
  }
  if (!c1_.allFinite() || !c2_.allFinite() || !c3_.allFinite() || !slopes_.allFinite()) {
    block_checks::Throw(kKind, me, "knots", block_checks::FormatVector(knots),
                        "knots far enough apart for finite slopes");
  }

  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &TrajectorySource::CalcY);
  ydot_ = DeclareVectorOutputPort("ydot", n, Feedthrough::None(), &TrajectorySource::CalcYdot);
  yddot_ = DeclareVectorOutputPort("yddot", n, Feedthrough::None(), &TrajectorySource::CalcYddot);
  DeclareTimeBreakpoints(knots_);
}

void TrajectorySource::ComputeSlopes() {
  const int n = size();
  const int m = static_cast<int>(knots_.size()) - 1;
  std::vector<double> h(m);
  Matrix del(n, m);  // the secants
  for (int j = 0; j < m; ++j) {
    h[j] = knots_[j + 1] - knots_[j];
    del.col(j) = (values_.col(j + 1) - values_.col(j)) / h[j];
  }
  slopes_.resize(n, m + 1);
  if (options_.interpolation == Interpolation::kLinear) {
    slopes_.leftCols(m) = del;
    slopes_.col(m).setZero();
    return;
  }
  if (m == 1 && !(options_.interpolation == Interpolation::kCubic &&
                  options_.end_condition == EndCondition::kClamped)) {
    slopes_.col(0) = del.col(0);  // two knots: the chord
    slopes_.col(1) = del.col(0);
    return;
  }

  if (options_.interpolation == Interpolation::kPchip) {
    for (int i = 0; i < n; ++i) {
      for (int k = 1; k < m; ++k) {
        const double a = del(i, k - 1), b = del(i, k);
        if (Sign(a) * Sign(b) <= 0.0) {
          slopes_(i, k) = 0.0;  // a local extremum (or flat): keeps the interpolant monotone
          continue;
        }
        // Weighted harmonic mean (w1 + w2) / (w1 / a + w2 / b), w1 = 2 h_k + h_k-1, w2 = h_k + 2 h_k-1,
        // scaled by max(|a|, |b|) against overflow.
        const double hs = h[k - 1] + h[k];
        const double w1 = (2.0 * h[k] + h[k - 1]) / (3.0 * hs), w2 = (h[k] + 2.0 * h[k - 1]) / (3.0 * hs);
        const double dmax = std::max(std::abs(a), std::abs(b)), dmin = std::min(std::abs(a), std::abs(b));
        slopes_(i, k) = dmin / (w1 * (b / dmax) + w2 * (a / dmax));
      }
      slopes_(i, 0) = PchipEnd(h[0], h[1], del(i, 0), del(i, 1));
      slopes_(i, m) = PchipEnd(h[m - 1], h[m - 2], del(i, m - 1), del(i, m - 2));
    }
    return;
  }

  // Cubic spline. Not-a-knot on 3 knots: the parabola through them.
  const EndCondition end = options_.end_condition;
  if (end == EndCondition::kNotAKnot && m == 2) {
    const Vector c = (del.col(1) - del.col(0)) / (h[0] + h[1]);
    slopes_.col(0) = del.col(0) - h[0] * c;
    slopes_.col(1) = del.col(0) + h[0] * c;
    slopes_.col(2) = del.col(0) + (h[0] + 2.0 * h[1]) * c;
    return;
  }
  // Row k: dl[k-1] d_k-1 + diag[k] d_k + du[k] d_k+1 = rhs(:, k).
  std::vector<double> dl(m, 0.0), diag(m + 1, 0.0), du(m, 0.0);
  Matrix rhs(n, m + 1);
  for (int k = 1; k < m; ++k) {  // second derivative continuous at t_k
    dl[k - 1] = h[k];
    diag[k] = 2.0 * (h[k - 1] + h[k]);
    du[k] = h[k - 1];
    rhs.col(k) = 3.0 * (h[k] * del.col(k - 1) + h[k - 1] * del.col(k));
  }
  switch (end) {
    case EndCondition::kClamped:
      diag[0] = 1.0;
      rhs.col(0) = options_.start_slope;
      diag[m] = 1.0;
      rhs.col(m) = options_.end_slope;
      break;
    case EndCondition::kNatural:  // p''(t_0) = 0: 2 d_0 + d_1 = 3 del_0; at t_m likewise
      diag[0] = 2.0;
      du[0] = 1.0;
      rhs.col(0) = 3.0 * del.col(0);
      dl[m - 1] = 1.0;
      diag[m] = 2.0;
      rhs.col(m) = 3.0 * del.col(m - 1);
      break;
    case EndCondition::kNotAKnot: {  // p''' continuous at t_1 and t_m-1 (m >= 3)
      const double s0 = h[0] + h[1], sm = h[m - 2] + h[m - 1];
      diag[0] = h[1];
      du[0] = s0;
      rhs.col(0) = ((h[0] + 2.0 * s0) * h[1] * del.col(0) + h[0] * h[0] * del.col(1)) / s0;
      dl[m - 1] = sm;
      diag[m] = h[m - 2];
      rhs.col(m) = (h[m - 1] * h[m - 1] * del.col(m - 2) + (2.0 * sm + h[m - 1]) * h[m - 2] * del.col(m - 1)) / sm;
      break;
    }
  }
  if (!SolveTridiagonal(std::move(dl), std::move(diag), std::move(du), rhs)) {
    block_checks::Throw(kKind, name(), "knots", block_checks::FormatVector(Eigen::Map<const Vector>(
                                                    knots_.data(), static_cast<Eigen::Index>(knots_.size()))),
                        "knots for which the spline's system is regular (it is singular)");
  }
  slopes_ = rhs;
}

int TrajectorySource::Piece(double t) const {
  if (t < knots_.front()) return -1;
  const int m = static_cast<int>(knots_.size()) - 1;
  if (t >= knots_.back()) return m;
  return static_cast<int>(std::upper_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1;
}

void TrajectorySource::CalcY(const Context& context, VectorRef y) const {
  const double t = context.time();
  const int j = Piece(t);
  if (j < 0) {
    y = values_.col(0);
  } else if (j == c1_.cols()) {
    y = values_.col(j);
  } else {
    const double s = t - knots_[j];
    y = values_.col(j) + s * (c1_.col(j) + s * (c2_.col(j) + s * c3_.col(j)));
  }
}

void TrajectorySource::CalcYdot(const Context& context, VectorRef ydot) const {
  const double t = context.time();
  const int j = Piece(t);
  if (j < 0 || j == c1_.cols()) {
    ydot.setZero();
  } else {
    const double s = t - knots_[j];
    ydot = c1_.col(j) + s * (2.0 * c2_.col(j) + (3.0 * s) * c3_.col(j));
  }
}

void TrajectorySource::CalcYddot(const Context& context, VectorRef yddot) const {
  const double t = context.time();
  const int j = Piece(t);
  if (j < 0 || j == c1_.cols()) {
    yddot.setZero();
  } else {
    const double s = t - knots_[j];
    yddot = 2.0 * c2_.col(j) + (6.0 * s) * c3_.col(j);
  }
}

}  // namespace blockwork
