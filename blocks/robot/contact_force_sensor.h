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

struct ContactForceSensorParams {
  double y_s{-0.40};  // surface height [m]
  double K_s{100.0};  // sensor stiffness, normal direction [N/m]
  void Validate(const std::string& name) const;
};

class ContactForceSensor final : public LeafSystem {
 public:
  explicit ContactForceSensor(ContactForceSensorParams params = {},
                              std::string name = "contact");

  const ContactForceSensorParams& params() const { return params_; }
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
