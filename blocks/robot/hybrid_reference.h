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
// Ḟ_d jumps at T_f (docs/model.md, "Departures and why"). Pieces are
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

/// Parameters of HybridReference: the stroke along the surface and the force
/// profile (docs/model.md §4).
struct HybridReferenceParams {
  double x0{0.40};   ///< x_0 = x_d(0), left end of the stroke [m], finite.
  double A_x{0.05};  ///< A_x, x amplitude [m] (x_d ∈ [x0, x0 + 2 A_x]), finite.
  double T_x{1.5};   ///< T_x, period of the stroke [s], finite and > 0.
  double a_f{-2.0};  ///< a_f, force amplitude [N] (< 0: pushing down), finite.
  double T_f{10.0};  ///< T_f, period and end of the force profile [s], finite and > 0.
  double t1{2.5};    ///< t_1, start of the plateau [s]; must be T_f/4.
  double t2{7.5};    ///< t_2, end of the plateau [s]; must be t_1 + T_f/2.
  double y_s{-0.40}; ///< y_s, surface height [m], finite; as ContactForceSensorParams::y_s.
  double K_s{100.0}; ///< K_s, sensor stiffness [N/m], finite and > 0; as
                     ///< ContactForceSensorParams::K_s.
  /// How many times the force profile runs back to back (1, the default: once,
  /// then F_d = 0); ≥ 1. Long-horizon runs repeat it: F_d(t) = F_d(t mod T_f) for
  /// t < force_repeats·T_f, with breakpoints in every period.
  int force_repeats{1};
  /// Throws blockwork::Error naming the block `name` and the bad parameter:
  /// a value out of the ranges above, or t1, t2 off T_f/4, t1 + T_f/2 (by
  /// more than 1e-9 T_f), where F_d would jump.
  void Validate(const std::string& name) const;
};

/// The reference and its derivatives at one time.
struct HybridReferenceValue {
  Vec2 x{Vec2::Zero()};    ///< x_dh = [x_d, y_d] [m].
  Vec2 xd{Vec2::Zero()};   ///< ẋ_dh [m/s].
  Vec2 xdd{Vec2::Zero()};  ///< ẍ_dh [m/s²].
  double F{0.0};           ///< F_d [N].
  double Fd{0.0};          ///< Ḟ_d [N/s].
  double Fdd{0.0};         ///< F̈_d [N/s²].
};

/// Closed-form evaluation of docs/model.md §4 at time t (t < 0 takes the
/// first piece of F_d). Does not validate `p`.
HybridReferenceValue EvaluateHybridReference(const HybridReferenceParams& p, double t);

/// Desired tool motion along the surface and desired normal force, as
/// functions of time only (docs/model.md §4).
class HybridReference final : public LeafSystem {
 public:
  /// Declares outputs x_d, xd_d, xdd_d, F_d, Fd_d, the "value" cache entry
  /// and the breakpoints of every force profile; throws blockwork::Error
  /// naming the block if `params` fail Validate or `name` is not a valid
  /// system name.
  explicit HybridReference(HybridReferenceParams params = {}, std::string name = "reference");
  /// The parameters the block was built with.
  const HybridReferenceParams& params() const { return params_; }

 private:
  void CalcValue(const Context& c, HybridReferenceValue& v) const;

  HybridReferenceParams params_;
  CacheIndex value_;
};

}  // namespace blockwork::robot
