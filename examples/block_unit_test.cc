// How to unit-test a block of your own, without a simulator
// (docs/examples.md; ctest example_block_unit_test.*). The block is a
// discrete integrator with saturation, written here; the tests call what
// the simulator would call, on the block's own context:
//   the update      block.CalcDiscreteUpdate(context, next)
//   the output      block.get_output_port("y").Eval(context)
//   the timing      block.periodic_discrete_updates()[0].period
//   a bad parameter throws blockwork::Error naming the block.
#include <blockwork/framework/leaf_system.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

using namespace blockwork;

// Discrete integrator with saturation (an accumulator with anti-windup):
//   input u (size 1); output y = s (Feedthrough::None: y shows the state);
//   discrete state s, s(0) = 0;
//   at t_k = k T:  s <- clamp(s + T u(t_k), -limit, limit).
// Throws blockwork::Error, naming the block, unless T > 0 and limit > 0.
class SaturatingAccumulator : public LeafSystem {
 public:
  SaturatingAccumulator(double period, double limit, std::string name = "acc")
      : LeafSystem(std::move(name)), period_(period), limit_(limit) {
    // Written as !(x > 0), not x <= 0, so that NaN is refused too.
    if (!(period > 0 && std::isfinite(period))) Throw("period", period, "finite and > 0");
    if (!(limit > 0)) Throw("limit", limit, "> 0");
    u_ = DeclareInputPort("u", 1);
    DeclareDiscreteState(Vector::Zero(1));
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), &SaturatingAccumulator::CalcY);
    DeclarePeriodicDiscreteUpdate(period, 0.0, &SaturatingAccumulator::Update);
  }

 private:
  [[noreturn]] void Throw(const char* parameter, double value, const char* expected) const {
    std::ostringstream message;
    message << "SaturatingAccumulator '" << name() << "': " << parameter << " = " << value << "; must be " << expected;
    throw Error(message.str());
  }
  void CalcY(const Context& c, VectorRef y) const { y = c.discrete_state(); }
  // Writes the next state from the current context; never changes the context.
  EventStatus Update(const Context& c, VectorRef next) const {
    next(0) = std::clamp(c.discrete_state()(0) + period_ * c.input(u_)(0), -limit_, limit_);
    return EventStatus::Succeeded();
  }
  double period_, limit_;
  InputPortIndex u_;
};

// The declared timing is what the simulator schedules: every 0.1 s from t = 0.
TEST(SaturatingAccumulator, DeclaresItsSamplePeriod) {
  const SaturatingAccumulator acc(0.1, 1.0);
  ASSERT_EQ(acc.periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(acc.periodic_discrete_updates()[0].period, 0.1);
  EXPECT_EQ(acc.periodic_discrete_updates()[0].offset, 0.0);
}

// One update adds T u; it is computed into `next`, and the context (and so
// the output) changes only when the caller commits it, as the simulator does.
TEST(SaturatingAccumulator, UpdateAddsPeriodTimesInput) {
  const SaturatingAccumulator acc(0.1, 1.0);
  auto context = acc.CreateDefaultContext();
  context->FixInputPortValue("u", Vector::Constant(1, 2.0));
  Vector next(1);
  const EventStatus status = acc.CalcDiscreteUpdate(*context, next);
  EXPECT_TRUE(status.succeeded());
  EXPECT_DOUBLE_EQ(next(0), 0.2);
  EXPECT_EQ(acc.get_output_port("y").Eval(*context)(0), 0.0);  // not committed yet

  context->get_mutable_discrete_state() = next;  // commit, as the simulator would
  EXPECT_DOUBLE_EQ(acc.get_output_port("y").Eval(*context)(0), 0.2);
  acc.CalcDiscreteUpdate(*context, next);
  EXPECT_DOUBLE_EQ(next(0), 0.4);
}

// The state never leaves [-limit, limit], in either direction.
TEST(SaturatingAccumulator, UpdateSaturatesAtTheLimit) {
  const SaturatingAccumulator acc(0.1, 1.0);
  auto context = acc.CreateDefaultContext();
  Vector next(1);
  context->get_mutable_discrete_state()(0) = 0.95;
  context->FixInputPortValue("u", Vector::Constant(1, 2.0));  // 0.95 + 0.2 > 1
  acc.CalcDiscreteUpdate(*context, next);
  EXPECT_EQ(next(0), 1.0);

  context->get_mutable_discrete_state()(0) = -0.95;
  context->FixInputPortValue("u", Vector::Constant(1, -2.0));
  acc.CalcDiscreteUpdate(*context, next);
  EXPECT_EQ(next(0), -1.0);
}

// A bad parameter is refused when the block is made, with a message that
// names the block (in a diagram of many blocks, that is the one to fix).
TEST(SaturatingAccumulator, BadPeriodThrowsNamingTheBlock) {
  try {
    SaturatingAccumulator acc(-0.1, 1.0, "pitch_integrator");
    FAIL() << "a negative period was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("SaturatingAccumulator 'pitch_integrator': period = -0.1"));
  }
}
