// ContactForceSensor: unilateral compliant contact of the tool with the rigid
// horizontal surface y = y_s, seen through the wrist sensor spring K_s
// (docs/model.md §2; paper eq. 3 with K_s = diag(100, 100), normal part only).
//
//   δ = y_s − y                    (penetration)
//   f_n = −K_s δ  if δ > 0, else 0  (≤ 0: the tool pushes down on the surface)
//   F_n = [0, f_n],  contact = 1 if δ > 0 else 0
//
// Inputs:  x (2, tool position).
// Outputs: F_n (2), contact (1); both read x directly.
// State:   none.
// Events:  witness "penetration" = δ (reads x; both directions, no-op handler): the
//          onset of contact is a kink in f_n, so the simulator stops there
//          and restarts the integrator instead of stepping over it. The guard
//          reads the input x (the simulator evaluates outputs first).
// Params:  ContactForceSensorParams {y_s = −0.40 m, K_s = 100 N/m}.
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Parameters of ContactForceSensor (docs/model.md §2).
struct ContactForceSensorParams {
  double y_s{-0.40};  ///< y_s, height of the surface y = y_s [m], finite.
  double K_s{100.0};  ///< K_s, sensor stiffness in the normal direction [N/m], finite and > 0.
  /// Throws blockwork::Error naming the block `name` and the parameter if
  /// y_s is not finite or K_s is not finite and > 0.
  void Validate(const std::string& name) const;
};

/// Unilateral spring contact of the tool with the surface y = y_s, as the
/// wrist sensor measures it (docs/model.md §2).
class ContactForceSensor final : public LeafSystem {
 public:
  /// Declares input x, outputs F_n and contact and the "penetration" witness;
  /// throws blockwork::Error naming the block if `params` fail Validate or
  /// `name` is not a valid system name.
  explicit ContactForceSensor(ContactForceSensorParams params = {},
                              std::string name = "contact");

  /// The parameters the block was built with.
  const ContactForceSensorParams& params() const { return params_; }
  /// Input x (2): the tool position [m]; only its y entry matters.
  InputPortIndex x_port() const { return x_; }

  /// δ = y_s − y for tool position x; > 0 means in contact.
  double Penetration(const Eigen::Ref<const Vector>& x) const { return params_.y_s - x(1); }

 private:
  void CalcFn(const Context& c, VectorRef y) const;
  void CalcContact(const Context& c, VectorRef y) const;

  ContactForceSensorParams params_;
  InputPortIndex x_;
};

}  // namespace blockwork::robot
