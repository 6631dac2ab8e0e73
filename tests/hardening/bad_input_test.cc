// Bad inputs through the whole stack (framework, primitive blocks, robot
// blocks, simulator, CSV output): each one is rejected with a message that
// names the culprit and says what was expected. Nothing crashes or hangs.
#include "support/error_of.h"
#include <blockwork/blocks/function_block.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/blocks/zero_order_hold.h>
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/blocks/robot/contact_force_sensor.h>
#include <blockwork/blocks/robot/flexible_joint_arm.h>
#include <blockwork/blocks/robot/hybrid_reference.h>
#include <blockwork/blocks/robot/joint_torque_controller.h>
#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace blockwork {
namespace {

using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::Not;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using test::ErrorOf;
using test::TimeIn;  // the number after "t = " in a message (NaN when there is none)

// ---- periods and steps ---------------------------------------------------

class Sampler : public LeafSystem {
 public:
  Sampler(double period, double offset) : LeafSystem("sampler") {
    DeclareDiscreteState(Vector::Zero(1));
    DeclarePeriodicDiscreteUpdate(period, offset, [](const Context& c, VectorRef x) {
      x(0) = c.discrete_state()(0) + 1.0;
    });
  }
};

TEST(BadInput, PeriodMustBeFiniteAndPositive) {
  for (double period : {0.0, -0.1, kNaN, kInf}) {
    SCOPED_TRACE(period);
    EXPECT_THAT(ErrorOf([&] { Sampler s(period, 0.0); }),
                HasSubstr("DeclarePeriodicDiscreteUpdate: system 'sampler' needs a finite period > 0, got"));
  }
  EXPECT_THAT(ErrorOf([] { Sampler s(0.1, -1.0); }),
              HasSubstr("DeclarePeriodicDiscreteUpdate: system 'sampler' needs a finite offset >= 0"));
  // The same rule, stated by a primitive block in its own words.
  const std::string zoh = ErrorOf([] { ZeroOrderHold z(1, 0.0, 0.0, "hold"); });
  EXPECT_THAT(zoh, HasSubstr("'hold'"));
  EXPECT_THAT(zoh, HasSubstr("period"));
  EXPECT_THAT(ErrorOf([] { ZeroOrderHold z(1, -0.01, 0.0, "hold"); }), HasSubstr("period"));
  EXPECT_THAT(ErrorOf([] { SignalLogger l(1, -1.0, 0.0, "log"); }), HasSubstr("'log'"));
}

// A small continuous diagram for the simulator-level checks: ẋ = f(t).
std::unique_ptr<Diagram> SourceIntoIntegrator(TimeFunctionSource::ReturningFunction f, int size = 1) {
  DiagramBuilder b("plant");
  auto* src = b.AddSystem<TimeFunctionSource>(size, std::move(f), "src");
  auto* integ = b.AddSystem<Integrator>(size, "x");
  b.Connect(src->get_output_port(), integ->get_input_port());
  return b.Build();
}

std::string ConfigError(const SimulatorConfig& config) {
  auto d = SourceIntoIntegrator([](double t) { return Vector::Constant(1, t); });
  return ErrorOf([&] {
    Simulator sim(*d, config);
    sim.AdvanceTo(0.1);
  });
}

TEST(BadInput, StepSettingsMustBeNonNegative) {
  SimulatorConfig c;
  c.max_step = -1.0;
  EXPECT_EQ(ConfigError(c), "SimulatorConfig.max_step = -1 is invalid: must be >= 0 (0: no limit)");
  c = {};
  c.max_step = kNaN;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.max_step = nan is invalid"));
  c = {};
  c.initial_step = -1e-3;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.initial_step = -0.001 is invalid: must be finite and >= 0"));
  c = {};
  c.initial_step = kNaN;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.initial_step = nan is invalid"));
  c = {};
  c.max_steps = -5;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.max_steps = -5 is invalid: must be > 0"));
}

TEST(BadInput, TolerancesMustBeFiniteAndNonNegative) {
  struct Case {
    double rtol, atol;
    const char* expected;
  };
  for (const Case& k : {Case{-1e-6, 1e-8, "SimulatorConfig.rtol = -1e-06 is invalid: must be finite and >= 0"},
                        Case{kNaN, 1e-8, "SimulatorConfig.rtol = nan is invalid: must be finite and >= 0"},
                        Case{kInf, 1e-8, "SimulatorConfig.rtol = inf is invalid: must be finite and >= 0"},
                        Case{1e-6, -1e-8, "SimulatorConfig.atol = -1e-08 is invalid: must be finite and >= 0"},
                        Case{1e-6, kNaN, "SimulatorConfig.atol = nan is invalid: must be finite and >= 0"},
                        Case{1e-6, -kInf, "SimulatorConfig.atol = -inf is invalid: must be finite and >= 0"}}) {
    SimulatorConfig c;
    c.rtol = k.rtol;
    c.atol = k.atol;
    EXPECT_EQ(ConfigError(c), k.expected);
  }
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams, IntegratorKind::kArkodeErk,
                              IntegratorKind::kArkodeEsdirk}) {
    SimulatorConfig c;
    c.integrator = kind;
    c.atol_per_state = Vector::Constant(1, kNaN);
    EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.atol_per_state[0] = nan is invalid")) << to_string(kind);
  }
  SimulatorConfig c;
  c.rtol = 0.0;
  c.atol = 0.0;
  EXPECT_THAT(ConfigError(c), HasSubstr("must be > 0 when rtol = 0"));
}

// ---- outputs of the wrong size ------------------------------------------

TEST(BadInput, SourceReturningWrongSizeNamesBlockPortAndTime) {
  // Right size until t = 0.5, then one entry too many.
  auto d = SourceIntoIntegrator([](double t) { return Vector::Constant(t < 0.5 ? 2 : 3, 1.0); }, 2);
  Simulator sim(*d);
  const std::string msg = ErrorOf([&] { sim.AdvanceTo(1.0); });
  EXPECT_THAT(msg, HasSubstr("TimeFunctionSource 'src': the function returned a vector of size 3 at t = "));
  EXPECT_THAT(msg, HasSubstr("for output port 'src.y' of size 2"));
  EXPECT_GE(TimeIn(msg), 0.5) << msg;
  EXPECT_LE(TimeIn(msg), 1.0) << msg;
  // Evaluated alone, in a unit test, the same check fires.
  TimeFunctionSource empty(1, [](double) { return Vector(); }, "empty");
  auto ctx = empty.CreateDefaultContext();
  EXPECT_THAT(ErrorOf([&] { empty.get_output_port().Eval(*ctx); }),
              HasSubstr("TimeFunctionSource 'empty': the function returned a vector of size 0 at t = 0"));
}

// ---- NaN / Inf born inside a block during a simulation -------------------

// src (t) -> f (y = g(u), direct feedthrough) -> integrator.
std::unique_ptr<Diagram> ThroughFunction(FunctionBlock::Function g) {
  DiagramBuilder b("loop");
  auto* src = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y(0) = t; }, "clock");
  auto* f = b.AddSystem<FunctionBlock>(1, 1, std::move(g), true, "f");
  auto* integ = b.AddSystem<Integrator>(1, "x");
  b.Connect(src->get_output_port(), f->get_input_port());
  b.Connect(f->get_output_port(), integ->get_input_port());
  return b.Build();
}

TEST(BadInput, FunctionWritingWrongSizeNamesBlockAndTime) {
  // Right size until t = 0.5, then one entry too many: in Release too, an
  // error, not a read past the end or a silently cut vector.
  auto d = ThroughFunction([](double, ConstVectorMap u, Vector& y) {
    if (u(0) < 0.5) y(0) = 1.0;
    else y = Vector::Constant(2, 1.0);
  });
  SimulatorConfig c;
  c.max_step = 0.01;
  Simulator sim(*d, c);
  const std::string msg = ErrorOf([&] { sim.AdvanceTo(1.0); });
  EXPECT_THAT(msg, HasSubstr("FunctionBlock 'f': the function wrote an output of size 2; expected 1 (at t = "));
  EXPECT_GE(TimeIn(msg), 0.5) << msg;
  EXPECT_LE(TimeIn(msg), 0.5 + 0.011) << msg;
}

TEST(BadInput, NanInsideABlockNamesBlockPortAndTime) {
  // sqrt(1 - t) is NaN for t > 1.
  auto d = ThroughFunction([](double, ConstVectorMap u, Vector& y) { y(0) = std::sqrt(1.0 - u(0)); });
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kArkodeErk}) {
    SimulatorConfig c;
    c.integrator = kind;
    c.max_step = 0.01;
    Simulator sim(*d, c);
    const std::string msg = ErrorOf([&] { sim.AdvanceTo(2.0); });
    EXPECT_THAT(msg, ContainsRegex("block 'loop/f', output port 'y' element 0 = -?nan")) << to_string(kind);
    // The first evaluation past t = 1 is within one (limited) step of it.
    EXPECT_GT(TimeIn(msg), 1.0) << msg;
    EXPECT_LE(TimeIn(msg), 1.0 + 0.011) << msg;
  }
}

TEST(BadInput, InfInsideABlockNamesBlockPortAndTime) {
  // exp(1000 (t - 0.5)) overflows for t > 0.5 + ln(DBL_MAX)/1000 = 1.2098.
  auto d = ThroughFunction([](double, ConstVectorMap u, Vector& y) { y(0) = std::exp(1000.0 * (u(0) - 0.5)); });
  SimulatorConfig c;
  c.max_step = 0.01;
  c.rtol = 1e-3;
  c.atol = 1e300;  // do not let the growth itself stop the run first
  Simulator sim(*d, c);
  const std::string msg = ErrorOf([&] { sim.AdvanceTo(2.0); });
  EXPECT_THAT(msg, HasSubstr("block 'loop/f', output port 'y' element 0 = inf")) << msg;
  EXPECT_GT(TimeIn(msg), 1.2098) << msg;
  EXPECT_LE(TimeIn(msg), 1.2098 + 0.011) << msg;
}

TEST(BadInput, NanInADiscreteUpdateNamesBlockAndTime) {
  // x_{k+1} = log(x_k - 1) goes below 1 and then NaN after a few samples.
  class Bad : public LeafSystem {
   public:
    Bad() : LeafSystem("bad") {
      DeclareDiscreteState(Vector::Constant(1, 10.0));
      DeclareVectorOutputPort("y", 1, Feedthrough::None(),
                              [](const Context& c, VectorRef y) { y = c.discrete_state(); });
      DeclarePeriodicDiscreteUpdate(0.25, 0.0, [](const Context& c, VectorRef x) {
        x(0) = std::log(c.discrete_state()(0) - 1.0);
      });
    }
  };
  DiagramBuilder b("d");
  b.AddSystem<Bad>();
  auto d = b.Build();
  Simulator sim(*d);
  // 10 -> log 9 = 2.197 -> log 1.197 = 0.180 -> log(-0.82) = NaN at the third sample, t = 0.5.
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(5.0); }),
              MatchesRegex("Simulator: non-finite discrete state at t = 0\\.5: block 'd/bad', discrete state "
                           "element 0 = -?nan after its periodic update"));
}

// SimulatorConfig::check_finite also checks the outputs evaluated after each
// step, before any publish, so a NaN that reaches only a logger never becomes
// a logged (plotted) value.
TEST(BadInput, NanInAnOutputThatOnlyReachesALoggerIsStillReported) {
  // No state reads f: only the checks on outputs can see the NaN before it
  // becomes a logged (plotted) value.
  DiagramBuilder b("open");
  auto* src = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y(0) = t; }, "clock");
  auto* f = b.AddSystem<FunctionBlock>(
      1, 1, [](double, ConstVectorMap u, Vector& y) { y(0) = std::sqrt(1.0 - u(0)); }, true, "f");
  auto* log = b.AddSystem<SignalLogger>(1, "log");
  auto* x = b.AddSystem<Integrator>(Vector::Constant(1, 1.0), "x");
  auto* zero = b.AddSystem<TimeFunctionSource>(1, [](double, VectorRef y) { y(0) = -1.0; }, "rate");
  b.Connect(src->get_output_port(), f->get_input_port());
  b.Connect(f->get_output_port(), log->get_input_port());
  b.Connect(zero->get_output_port(), x->get_input_port());
  auto d = b.Build();
  SimulatorConfig c;
  c.max_step = 0.01;
  Simulator sim(*d, c);
  const std::string msg = ErrorOf([&] { sim.AdvanceTo(2.0); });
  EXPECT_THAT(msg, HasSubstr("'open/f'")) << msg;
  EXPECT_THAT(msg, HasSubstr("'y'")) << msg;
  EXPECT_GT(TimeIn(msg), 1.0) << msg;
  EXPECT_LE(TimeIn(msg), 1.0 + 0.011) << msg;
}

// ---- parameters out of range, rejected at construction --------------------

TEST(BadInput, RobotParametersOutOfRangeAreRejectedAtConstruction) {
  {
    robot::FlexibleJointArmParams p;
    p.Kj = robot::Vec2(100.0, -5.0);
    const std::string msg = ErrorOf([&] { robot::FlexibleJointArm arm(p, "arm"); });
    EXPECT_THAT(msg, HasSubstr("'arm'"));
    EXPECT_THAT(msg, HasSubstr("'Kj'"));
    EXPECT_THAT(msg, HasSubstr("-5"));
  }
  {
    robot::FlexibleJointArmParams p;
    p.Hm = robot::Vec2(0.0, 1.0);
    EXPECT_THAT(ErrorOf([&] { robot::FlexibleJointArm arm(p, "arm"); }), HasSubstr("'Hm'"));
  }
  {
    robot::ContactForceSensorParams p;
    p.K_s = 0.0;
    const std::string msg = ErrorOf([&] { robot::ContactForceSensor s(p, "sensor"); });
    EXPECT_THAT(msg, HasSubstr("'sensor'"));
    EXPECT_THAT(msg, HasSubstr("'K_s' is 0"));
  }
  {
    robot::HybridReferenceParams p;
    p.K_s = 0.0;
    EXPECT_THAT(ErrorOf([&] { robot::HybridReference r(p, "ref"); }), HasSubstr("'K_s' is 0"));
  }
  {
    robot::JointTorqueControllerParams p;
    p.phi_j = -0.1;
    EXPECT_EQ(ErrorOf([&] { robot::JointTorqueController c(p, "tc"); }),
              "JointTorqueController 'tc': parameter 'phi_j' is -0.1; expected a finite value >= 0");
  }
  {
    robot::SlidingObserverParams p;
    p.eps_o = -1e-3;
    const std::string msg = ErrorOf([&] { robot::SlidingObserver o(p, "obs"); });
    EXPECT_THAT(msg, HasSubstr("'obs'"));
    EXPECT_THAT(msg, HasSubstr("eps_o"));
    EXPECT_THAT(msg, HasSubstr(">= 0"));
  }
  {
    robot::StribeckFrictionParams p;
    p.mu_s = 0.1;
    p.mu_c = 0.15;
    const std::string msg = ErrorOf([&] { robot::StribeckFriction f(p, "friction"); });
    EXPECT_THAT(msg, HasSubstr("'friction'"));
    EXPECT_THAT(msg, HasSubstr("'mu_s' is 0.1; expected >= mu_c = 0.15"));
  }
  {
    robot::StribeckFrictionParams p;
    p.mu_c = kNaN;
    EXPECT_THAT(ErrorOf([&] { robot::StribeckFriction f(p, "friction"); }), HasSubstr("'mu_c'"));
  }
  // The defaults (the spec's values) are accepted.
  EXPECT_EQ(ErrorOf([] {
              robot::FlexibleJointArm arm;
              robot::ContactForceSensor s;
              robot::StribeckFriction f;
              robot::JointTorqueController c;
              robot::SlidingObserver o;
              robot::HybridReference r;
            }),
            "(no error)");
}

// ---- output files that cannot be written ---------------------------------

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("blockwork_hardening_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

SignalLog SmallLog() {
  SignalLog log(2);
  log.Append(0.0, Vector::Constant(2, 1.0));
  log.Append(0.5, Vector::Constant(2, 2.0));
  return log;
}

TEST(BadInput, CsvUnderAFileOrAMissingFolderIsAnErrorNotACrash) {
  TempDir dir;
  const auto blocker = dir.path() / "not_a_folder";
  std::ofstream(blocker) << "a regular file\n";
  const SignalLog log = SmallLog();
  // The parent "folder" is a regular file: no permission trick (CI runs as root).
  const std::string under_file = (blocker / "log.csv").string();
  std::string msg = ErrorOf([&] { log.WriteCsv(under_file); });
  EXPECT_THAT(msg, HasSubstr("SignalLog::WriteCsv: cannot write '" + under_file + "'"));
  EXPECT_THAT(msg, HasSubstr("cannot create a file in folder '" + blocker.string() + "' (Not a directory)"));
  const std::string missing = (dir.path() / "no" / "such" / "dir" / "log.csv").string();
  msg = ErrorOf([&] { log.WriteCsv(missing); });
  EXPECT_THAT(msg, HasSubstr("cannot write '" + missing + "'"));
  EXPECT_THAT(msg, HasSubstr("No such file or directory"));
  // Nothing was left behind, and the blocker is untouched.
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  EXPECT_TRUE(std::filesystem::is_regular_file(blocker));
}

TEST(BadInput, CsvOntoAFolderLeavesNoTemporaryFileAndKeepsTheFolder) {
  TempDir dir;
  const auto target = dir.path() / "results.csv";
  std::filesystem::create_directories(target / "inside");  // a folder where the file should go
  const std::string msg = ErrorOf([&] { SmallLog().WriteCsv(target.string()); });
  EXPECT_THAT(msg, HasSubstr("SignalLog::WriteCsv: cannot write '" + target.string() + "'"));
  EXPECT_TRUE(std::filesystem::is_directory(target / "inside"));
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp."))) << "temporary file left behind";
}

TEST(BadInput, CsvReplacesAnOldFileWholeAndLeavesNoTemporaryFile) {
  TempDir dir;
  const auto target = dir.path() / "results.csv";
  std::ofstream(target) << "old contents that are longer than the new ones, on purpose\n"
                        << std::string(4096, 'x') << "\n";
  SmallLog().WriteCsv(target.string(), {"a", "b"});
  std::ifstream in(target);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "time,a,b\n0,1,1\n0.5,2,2\n");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);
}

TEST(BadInput, AtomicFileWriterOfTheRunsReportsUnwritablePathsAndLeavesNoTemporary) {
  TempDir dir;
  const auto blocker = dir.path() / "file";
  std::ofstream(blocker) << "x\n";
  const std::string under_file = (blocker / "metrics.json").string();
  EXPECT_THAT(ErrorOf([&] { WriteFileAtomically(under_file, "{}"); }),
              HasSubstr("WriteFileAtomically: cannot write '" + under_file + "': cannot create a file in folder '" +
                        blocker.string() + "' (Not a directory)"));
  // Onto a folder: the rename fails, the temporary file is removed.
  const auto folder = dir.path() / "metrics.json";
  std::filesystem::create_directories(folder / "x");
  EXPECT_THAT(ErrorOf([&] { WriteFileAtomically(folder.string(), "{}", "Trace::WriteCsv"); }),
              HasSubstr("Trace::WriteCsv: cannot write '" + folder.string() + "': rename from '"));
  EXPECT_TRUE(std::filesystem::is_directory(folder / "x"));
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_THAT(e.path().filename().string(), Not(HasSubstr(".tmp"))) << "temporary file left behind";
  // And a normal write replaces an old file whole.
  const auto ok = dir.path() / "ok.json";
  std::ofstream(ok) << std::string(1000, 'z');
  WriteFileAtomically(ok.string(), "{\"ok\": true}\n");
  std::ifstream in(ok);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), "{\"ok\": true}\n");
}

TEST(BadInput, AtomicFileWritersOfOneFileNeverShareATemporary) {
  // Four threads (standing in for the processes of a sweep) replace one file
  // 50 times each: every read sees one writer's text whole, and nothing else
  // is left in the folder.
  TempDir dir;
  const std::string path = (dir.path() / "trace.csv").string();
  std::vector<std::string> texts;
  for (char c : {'a', 'b', 'c', 'd'}) texts.push_back(std::string(200000, c) + "\n");
  std::vector<std::thread> writers;
  std::vector<std::string> errors(texts.size());  // one slot per writer: no shared writes
  for (size_t w = 0; w < texts.size(); ++w)
    writers.emplace_back([&, w] {
      errors[w] = ErrorOf([&] {
        for (int k = 0; k < 50; ++k) WriteFileAtomically(path, texts[w]);
      });
    });
  int reads = 0, whole = 0;
  while (reads < 200) {
    std::ifstream in(path);
    if (!in) continue;  // before the first rename
    const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ++reads;
    whole += std::find(texts.begin(), texts.end(), got) != texts.end();
  }
  for (auto& w : writers) w.join();
  for (const std::string& e : errors) EXPECT_EQ(e, "(no error)");
  EXPECT_EQ(whole, reads);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"trace.csv"});
  // A new file gets the permissions of any new file (the umask decides).
  const auto plain = dir.path() / "plain.txt";
  std::ofstream(plain) << "x";
  EXPECT_EQ(std::filesystem::status(path).permissions(), std::filesystem::status(plain).permissions());
}

}  // namespace
}  // namespace blockwork
