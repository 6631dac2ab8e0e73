#include <blockwork/blocks/robot/hybrid_reference.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>
#include <vector>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "HybridReference";
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void HybridReferenceParams::Validate(const std::string& name) const {
  using block_checks::FormatDouble;
  // The physical ranges of docs/model.md §4: a planar arm's workspace and
  // forces, with times the simulator resolves; beyond them a value (1e308)
  // would only overflow the outputs.
  auto in_range = [&](const char* param, double value, double lo, double hi, const char* unit) {
    if (!(value >= lo && value <= hi))
      block_checks::Throw(kKind, name, param, FormatDouble(value),
                          "a value in [" + FormatDouble(lo) + ", " + FormatDouble(hi) + "] " + unit +
                              " (docs/model.md §4)");
  };
  in_range("x0", x0, -100.0, 100.0, "m");
  in_range("A_x", A_x, -100.0, 100.0, "m");
  in_range("T_x", T_x, 1e-6, 1e9, "s");
  in_range("a_f", a_f, -1e6, 1e6, "N");
  in_range("T_f", T_f, 1e-6, 1e9, "s");
  block_checks::CheckNonNegative(kKind, name, "t1", t1);
  if (force_repeats < 1)
    block_checks::Throw(kKind, name, "force_repeats", std::to_string(force_repeats), "an integer >= 1");
  if (!(t2 >= t1 && t2 <= T_f)) {
    block_checks::Throw(kKind, name, "t2", FormatDouble(t2),
                        "t1 <= t2 <= T_f (t1 = " + FormatDouble(t1) + ", T_f = " +
                            FormatDouble(T_f) + ")");
  }
  in_range("y_s", y_s, -100.0, 100.0, "m");
  block_checks::CheckPositive(kKind, name, "K_s", K_s);
  // The pieces of docs/model.md §4 join continuously only when the first sine
  // peaks at t1 and the third one reaches zero at T_f; elsewhere F_d (hence
  // y_d) jumps.
  const double tol = 1e-9 * T_f;
  if (std::abs(t1 - 0.25 * T_f) > tol) {
    block_checks::Throw(kKind, name, "t1", FormatDouble(t1),
                        "T_f/4 = " + FormatDouble(0.25 * T_f) +
                            " (otherwise F_d jumps at t1: the first sine must peak there)");
  }
  if (std::abs(t2 - t1 - 0.5 * T_f) > tol) {
    block_checks::Throw(kKind, name, "t2", FormatDouble(t2),
                        "t1 + T_f/2 = " + FormatDouble(t1 + 0.5 * T_f) +
                            " (otherwise F_d jumps at T_f: the last sine must end at zero)");
  }
}

HybridReferenceValue EvaluateHybridReference(const HybridReferenceParams& p, double t) {
  const double wx = 2.0 * kPi / p.T_x;
  const double wf = 2.0 * kPi / p.T_f;
  double F = 0.0, Fd = 0.0, Fdd = 0.0;
  auto sine = [&](double phase) {
    F = p.a_f * std::sin(phase);
    Fd = p.a_f * wf * std::cos(phase);
    Fdd = -p.a_f * wf * wf * std::sin(phase);
  };
  // Time within the current repeat of the force profile.
  double tf = t;
  if (p.force_repeats > 1 && t >= p.T_f && t < p.force_repeats * p.T_f) tf = t - std::floor(t / p.T_f) * p.T_f;
  if (tf < p.t1) {
    sine(wf * tf);
  } else if (tf < p.t2) {
    F = p.a_f;
  } else if (tf < p.T_f) {
    sine(wf * (tf - p.t2 + p.t1));
  }  // else: no force after the last repeat
  HybridReferenceValue v;
  v.F = F;
  v.Fd = Fd;
  v.Fdd = Fdd;
  v.x = Vec2(p.x0 + p.A_x * (1.0 - std::cos(wx * t)), p.y_s + F / p.K_s);
  v.xd = Vec2(p.A_x * wx * std::sin(wx * t), Fd / p.K_s);
  v.xdd = Vec2(p.A_x * wx * wx * std::cos(wx * t), Fdd / p.K_s);
  return v;
}

HybridReference::HybridReference(HybridReferenceParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  value_ = DeclareCacheEntry<HybridReferenceValue>("value", Feedthrough::None(), &HybridReference::CalcValue);
  // Every port is a view of a member of the cache entry.
  DeclareCacheOutputPort("x_d", value_, &HybridReferenceValue::x);
  DeclareCacheOutputPort("xd_d", value_, &HybridReferenceValue::xd);
  DeclareCacheOutputPort("xdd_d", value_, &HybridReferenceValue::xdd);
  DeclareCacheOutputPort("F_d", value_, &HybridReferenceValue::F);
  DeclareCacheOutputPort("Fd_d", value_, &HybridReferenceValue::Fd);
  std::vector<double> breakpoints;
  for (int k = 0; k < params_.force_repeats; ++k)
    for (double t : {params_.t1, params_.t2, params_.T_f}) breakpoints.push_back(k * params_.T_f + t);
  DeclareTimeBreakpoints(breakpoints);
}

void HybridReference::CalcValue(const Context& c, HybridReferenceValue& v) const {
  v = EvaluateHybridReference(params_, c.time());
}

}  // namespace blockwork::robot
