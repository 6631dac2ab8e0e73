#include <blockwork/blocks/robot/contact_force_sensor.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "ContactForceSensor";
}

void ContactForceSensorParams::Validate(const std::string& name) const {
  block_checks::CheckFinite(kKind, name, "y_s", y_s);
  block_checks::CheckPositive(kKind, name, "K_s", K_s);
}

ContactForceSensor::ContactForceSensor(ContactForceSensorParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  x_ = DeclareInputPort("x", 2);
  DeclareVectorOutputPort("F_n", 2, Feedthrough::On({x_}), &ContactForceSensor::CalcFn);
  DeclareVectorOutputPort("contact", 1, Feedthrough::On({x_}), &ContactForceSensor::CalcContact);
  DeclareWitnessFunction(
      "penetration", CrossingDirection::kBoth, Feedthrough::On({x_}),
      [this](const Context& c) { return Penetration(c.input(x_)); },
      [](Context&) {});  // nothing to change: the stop and restart is the point
}

void ContactForceSensor::CalcFn(const Context& c, VectorRef y) const {
  const double delta = Penetration(c.input(x_));
  y(0) = 0.0;
  y(1) = delta > 0.0 ? -params_.K_s * delta : 0.0;
}

void ContactForceSensor::CalcContact(const Context& c, VectorRef y) const {
  y(0) = Penetration(c.input(x_)) > 0.0 ? 1.0 : 0.0;
}

}  // namespace blockwork::robot
