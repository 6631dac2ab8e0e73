// Tests of the ContactForceSensor block (docs/model.md §2): unilateral spring force,
// contact indicator, penetration witness.
#include <blockwork/blocks/robot/contact_force_sensor.h>

#include <blockwork/blocks/robot/flexible_joint_arm.h>
#include <blockwork/framework/context.h>
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"

#include <gtest/gtest.h>

#include <string>

namespace blockwork::robot {
namespace {

class ContactForceSensorTest : public ::testing::Test {
 protected:
  void SetY(double y) { ctx_->FixInputPortValue("x", Vector(Eigen::Vector2d(0.42, y))); }
  Vector Fn() { return sensor_.get_output_port("F_n").Eval(*ctx_); }
  double Contact() { return sensor_.get_output_port("contact").Eval(*ctx_)(0); }
  double Witness() { return sensor_.CalcWitnessValue(*ctx_, 0); }

  ContactForceSensor sensor_;  // defaults (docs/model.md §2): y_s = −0.40, K_s = 100
  std::unique_ptr<Context> ctx_ = sensor_.CreateDefaultContext();
};

TEST_F(ContactForceSensorTest, PortsAndFeedthrough) {
  ASSERT_EQ(sensor_.num_input_ports(), 1);
  EXPECT_EQ(sensor_.get_input_port("x").size(), 2);
  EXPECT_EQ(sensor_.get_output_port("F_n").size(), 2);
  EXPECT_EQ(sensor_.get_output_port("contact").size(), 1);
  const InputPortIndex x = sensor_.get_input_port("x").index();
  EXPECT_TRUE(sensor_.get_output_port("F_n").HasDirectFeedthrough(x));
  EXPECT_TRUE(sensor_.get_output_port("contact").HasDirectFeedthrough(x));
  EXPECT_EQ(sensor_.num_continuous_states(), 0);
}

TEST_F(ContactForceSensorTest, NoForceOutOfContact) {
  for (double y : {-0.3999, -0.39, 0.0, 0.5}) {
    SetY(y);
    EXPECT_EQ(Fn(), Vector::Zero(2)) << "y = " << y;
    EXPECT_EQ(Contact(), 0.0);
  }
}

TEST_F(ContactForceSensorTest, SpringForceInContact) {
  // δ = 0.003 m → f_n = −100 · 0.003 = −0.3 N (the tool pushes down).
  SetY(-0.403);
  Vector F = Fn();
  EXPECT_EQ(F(0), 0.0);
  EXPECT_NEAR(F(1), -0.3, 1e-13);
  EXPECT_EQ(Contact(), 1.0);
  // The nominal force goal −2 N (docs/model.md §4) is 2 cm of spring compression.
  SetY(-0.42);
  EXPECT_NEAR(Fn()(1), -2.0, 1e-12);
  // Independent of the x coordinate.
  ctx_->FixInputPortValue("x", Vector(Eigen::Vector2d(-0.3, -0.42)));
  EXPECT_NEAR(Fn()(1), -2.0, 1e-12);
}

TEST_F(ContactForceSensorTest, ForceIsContinuousAtTheSurface) {
  SetY(-0.40);
  EXPECT_EQ(Fn()(1), 0.0);
  EXPECT_EQ(Contact(), 0.0);  // δ = 0 is not contact
  SetY(-0.40 - 1e-9);
  EXPECT_NEAR(Fn()(1), -1e-7, 1e-12);
}

TEST_F(ContactForceSensorTest, WitnessIsPenetrationAndChangesSignAtTheSurface) {
  ASSERT_EQ(sensor_.witness_functions().size(), 1u);
  EXPECT_EQ(sensor_.witness_functions()[0].direction, CrossingDirection::kBoth);
  SetY(-0.403);
  EXPECT_NEAR(Witness(), 0.003, 1e-15);
  SetY(-0.39);
  EXPECT_NEAR(Witness(), -0.01, 1e-15);
  SetY(-0.40 + 1e-7);
  EXPECT_LT(Witness(), 0.0);
  EXPECT_EQ(Contact(), 0.0);
  SetY(-0.40 - 1e-7);
  EXPECT_GT(Witness(), 0.0);
  EXPECT_EQ(Contact(), 1.0);
  SetY(-0.40);
  EXPECT_EQ(Witness(), 0.0);
  // The handler changes nothing in the context.
  SetY(-0.41);
  const Vector before = Fn();
  sensor_.HandleWitness(*ctx_, 0);
  EXPECT_EQ(Fn(), before);
}

TEST_F(ContactForceSensorTest, ParametersAreUsed) {
  ContactForceSensor other({0.1, 250.0});
  auto ctx = other.CreateDefaultContext();
  ctx->FixInputPortValue("x", Vector(Eigen::Vector2d(0.0, 0.09)));
  EXPECT_NEAR(other.get_output_port("F_n").Eval(*ctx)(1), -2.5, 1e-12);
}

TEST(ContactForceSensorValidation, NonPositiveStiffnessThrowsNamingIt) {
  for (double K : {0.0, -100.0}) {
    const std::string m = test::ErrorOf([&] { ContactForceSensor s({-0.4, K}, "sensor"); });
    EXPECT_NE(m.find("ContactForceSensor"), std::string::npos) << m;
    EXPECT_NE(m.find("sensor"), std::string::npos) << m;
    EXPECT_NE(m.find("K_s"), std::string::npos) << m;
  }
  EXPECT_EQ(test::ErrorOf([] { ContactForceSensor s({std::nan(""), 100.0}, "sensor"); }),
            "ContactForceSensor 'sensor': parameter 'y_s' is nan; expected a finite value");
}

}  // namespace
}  // namespace blockwork::robot

// Beyond the block-level tests: in a small diagram (arm + sensor, no friction),
// the simulator must stop on the penetration witness at contact onset.
namespace blockwork::robot {
namespace {

TEST(ContactForceSensorInDiagram, SimulatorStopsAtContactOnset) {
  // The tool starts 1 cm above the surface, at rest; the motors hold gravity
  // and add a constant 5 N downward push at the tool, so it falls onto the
  // surface and is caught by the sensor spring.
  FlexibleJointArmParams ap = FlexibleJointArm::SpecInitialCondition({}, Vec2(0.40, -0.39));
  const Vec2 u = Gravity(ap.geometry, ap.q0) +
                 Jacobian(ap.geometry, ap.q0).transpose() * Vec2(0.0, -5.0);
  DiagramBuilder b("contact_drop");
  b.AddSystem<FlexibleJointArm>(ap, "arm");
  b.AddSystem<ContactForceSensor>(ContactForceSensorParams{}, "contact");
  b.Connect("arm.x", "contact.x");
  b.Connect("contact.F_n", "arm.F_s");  // frictionless: F_s = F_n
  b.ExportInput(b.GetInputPortByName("arm.u"), "u");
  b.ExportOutput(b.GetOutputPortByName("arm.x"), "x");
  b.ExportOutput(b.GetOutputPortByName("contact.F_n"), "F_n");
  std::unique_ptr<Diagram> d = b.Build();
  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-11;
  Simulator sim(*d, config);
  sim.get_mutable_context().FixInputPortValue("u", Vector(u));
  long events_seen = 0;
  double first_event_t = -1.0, first_event_y = 0.0;
  sim.set_monitor([&](const Context& c) {
    if (sim.stats().witness_events > events_seen) {
      events_seen = sim.stats().witness_events;
      if (first_event_t < 0) {
        first_event_t = c.time();
        first_event_y = d->get_output_port("x").Eval(c)(1);
      }
    }
    return MonitorStatus::Continue();
  });
  sim.AdvanceTo(0.5);
  ASSERT_GE(sim.stats().witness_events, 1);
  EXPECT_GT(first_event_t, 0.0);
  // Located on the surface to well within the integration tolerance.
  EXPECT_NEAR(first_event_y, -0.40, 1e-7);
  // And by the end the tool is pressing on the surface.
  const Vector F_n = d->get_output_port("F_n").Eval(sim.get_context());
  EXPECT_LT(F_n(1), 0.0);
}

TEST_F(ContactForceSensorTest, EvaluationDoesNotAllocate) {
  SetY(-0.41);
  Vector F(2), c(1);
  double w = 0.0;
  const long n = test::CountAllocations([&] {
    sensor_.CalcOutput(*ctx_, OutputPortIndex(0), F);
    sensor_.CalcOutput(*ctx_, OutputPortIndex(1), c);
    w = sensor_.CalcWitnessValue(*ctx_, 0);
  });
  EXPECT_EQ(n, 0);
  EXPECT_NEAR(F(1), -1.0, 1e-12);
  EXPECT_NEAR(w, 0.01, 1e-15);
}

}  // namespace
}  // namespace blockwork::robot
