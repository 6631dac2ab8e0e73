// The thread rules: one thread at a time per Simulator (a second AdvanceTo
// while one runs throws, touching nothing), and simulators of one shared
// Diagram in parallel threads give the serial results. Run under
// ThreadSanitizer too (scripts/test.sh, build-tsan).
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>

namespace blockwork::simtest {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

TEST(SimulatorThreads, ASecondAdvanceWhileOneRunsThrowsAndTouchesNothing) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  Simulator sim(ode);
  std::mutex m;
  std::condition_variable cv;
  bool running = false, tried = false;
  std::string second_error;
  // The first call waits in its monitor (after its first step) until the
  // other thread has tried; the order is forced, not raced.
  sim.set_monitor([&](const Context&) {
    std::unique_lock<std::mutex> lock(m);
    if (!running) {
      running = true;
      cv.notify_all();
      cv.wait(lock, [&] { return tried; });
    }
    return MonitorStatus::Continue();
  });
  std::thread first([&] { sim.AdvanceTo(1.0); });
  std::thread second([&] {
    {
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return running; });
    }
    second_error = ErrorOf([&] { sim.AdvanceTo(2.0); });
    std::lock_guard<std::mutex> lock(m);
    tried = true;
    cv.notify_all();
  });
  first.join();
  second.join();
  EXPECT_EQ(second_error,
            "Simulator::AdvanceTo: the simulator is already running Initialize or AdvanceTo (in another thread, or a "
            "handler or monitor called back into it); use one thread at a time per Simulator and its Context");
  EXPECT_EQ(sim.get_context().time(), 1.0);  // the first call's result, undisturbed
  EXPECT_NEAR(sim.get_context().continuous_state()(0), std::exp(-1.0), 1e-5);
  sim.AdvanceTo(2.0);  // once it returned, the simulator is free again
  EXPECT_EQ(sim.get_context().time(), 2.0);
}

TEST(SimulatorThreads, AMonitorThatCallsBackIntoItsSimulatorThrows) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  Simulator sim(ode);
  sim.set_monitor([&](const Context&) {
    sim.AdvanceTo(5.0);
    return MonitorStatus::Continue();
  });
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(1.0); }), HasSubstr("Simulator::AdvanceTo: the simulator is already running"));
}

// A shared diagram, one simulator per thread: the same bits as serial runs.
TEST(SimulatorThreads, SimulatorsOfOneDiagramRunInParallel) {
  DiagramBuilder b("loop");
  Matrix a(2, 2);
  a << 0, 1, -4, -0.5;
  b.AddSystem<LinearOde>("osc", a, (Vector(2) << 1.0, 0.0).finished());
  b.AddSystem<DiscreteAffine>("tick", 1.0, 1.0, 0.0, 0.01);
  auto d = b.Build();
  auto run = [&](double x0) {
    auto context = d->CreateDefaultContext();
    context->get_mutable_continuous_state()(0) = x0;
    Simulator sim(*d, std::move(context));
    sim.AdvanceTo(2.0);
    return Vector(sim.get_context().continuous_state());
  };
  std::vector<Vector> serial, parallel(4);
  for (int i = 0; i < 4; ++i) serial.push_back(run(1.0 + i));
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([&, i] { parallel[i] = run(1.0 + i); });
  for (auto& t : threads) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(parallel[i], serial[i]) << i;
}

}  // namespace
}  // namespace blockwork::simtest
