// HybridReference: desired tool motion along the surface and desired normal
// force into it, in closed form (docs/model.md §4; paper §4, its force
// profile F(t)).
//
//   x_d(t) = x_0 + A_x (1 − cos(2π t/T_x))
//   F_d(t) = a_f sin(2π t/T_f)              t < t_1
//          = a_f                             t_1 ≤ t < t_2
//          = a_f sin(2π (t − t_2 + t_1)/T_f) t_2 ≤ t < T_f
//          = 0                               t ≥ T_f
//   y_d(t) = y_s + F_d(t)/K_s   (force goal as a position goal through the sensor spring)
//   x_dh = [x_d, y_d], with ẋ_dh, ẍ_dh, F_d, Ḟ_d all differentiated analytically.
//
// F_d is continuous only if t_1 = T_f/4 and t_2 − t_1 = T_f/2 (the default
// values); other values throw at construction. F_d is C¹ at t_1 and t_2 but
// Ḟ_d jumps at T_f (docs/model.md, "Changes to the spec"). Pieces are
// right-continuous: at a breakpoint the value of the piece that starts there.
//
// Inputs:  none.
// Outputs: x_d (2), xd_d (2), xdd_d (2), F_d (1), Fd_d (1); functions of time only.
// Cache:   "value", the whole HybridReferenceValue at the context's time, so the
//          trigonometry runs once per evaluation; every output is a view of
//          one of its members.
// State:   none.
// Events:  time breakpoints t_1, t_2, T_f (F̈_d jumps at t_1, t_2; Ḟ_d at T_f),
//          shifted by k·T_f for each repeat of the force profile.
// Params:  HybridReferenceParams (docs/model.md §4 defaults; y_s, K_s as in §2).
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

struct HybridReferenceParams {
  double x0{0.40};   // x_d(0), left end of the stroke [m]
  double A_x{0.05};  // x amplitude [m] (x_d ∈ [x0, x0 + 2 A_x])
  double T_x{1.5};   // x period [s]
  double a_f{-2.0};  // force amplitude [N] (< 0: pushing down)
  double T_f{10.0};  // force period and end of the force profile [s]
  double t1{2.5};    // start of the plateau [s]
  double t2{7.5};    // end of the plateau [s]
  double y_s{-0.40}; // surface height [m]
  double K_s{100.0}; // sensor stiffness [N/m]
  /// How many times the force profile runs back to back (1, the default: once,
  /// then F_d = 0). Long-horizon runs repeat it: F_d(t) = F_d(t mod T_f) for
  /// t < force_repeats·T_f, with breakpoints in every period.
  int force_repeats{1};
  void Validate(const std::string& name) const;
};

/// The reference and its derivatives at one time.
struct HybridReferenceValue {
  Vec2 x{Vec2::Zero()};    // x_dh
  Vec2 xd{Vec2::Zero()};   // ẋ_dh
  Vec2 xdd{Vec2::Zero()};  // ẍ_dh
  double F{0.0};           // F_d
  double Fd{0.0};          // Ḟ_d
  double Fdd{0.0};         // F̈_d
};

/// Closed-form evaluation of docs/model.md §4 at time t.
HybridReferenceValue EvaluateHybridReference(const HybridReferenceParams& p, double t);

class HybridReference final : public LeafSystem {
 public:
  explicit HybridReference(HybridReferenceParams params = {}, std::string name = "reference");
  const HybridReferenceParams& params() const { return params_; }

 private:
  void CalcValue(const Context& c, HybridReferenceValue& v) const;

  HybridReferenceParams params_;
  CacheIndex value_;
};

}  // namespace blockwork::robot
