#include <blockwork/blocks/signal_logger.h>

#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& tag) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("blockwork_logger_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SignalLogger, DeclaresAPublishAndNoOutputs) {
  SignalLogger step(2, "step");
  SignalLogger rate(2, 0.01, 0.005, "rate");
  EXPECT_EQ(step.num_output_ports(), 0);
  ASSERT_EQ(step.publish_events().size(), 1u);
  EXPECT_EQ(step.publish_events()[0].period, 0.0);  // per step
  EXPECT_TRUE(step.per_step());
  ASSERT_EQ(rate.publish_events().size(), 1u);
  EXPECT_EQ(rate.publish_events()[0].period, 0.01);
  EXPECT_EQ(rate.publish_events()[0].offset, 0.005);
  EXPECT_FALSE(rate.per_step());
}

TEST(SignalLogger, LogLivesInTheContext) {
  SignalLogger logger(2, "log");
  auto a = logger.CreateDefaultContext();
  auto b = logger.CreateDefaultContext();
  EXPECT_TRUE(logger.GetLog(*a).empty());
  EXPECT_EQ(logger.GetLog(*a).size(), 2);
  a->FixInputPortValue(logger.u(), Vec({1.0, 2.0}));
  a->SetTime(0.5);
  logger.Publish(*a);
  a->FixInputPortValue(logger.u(), Vec({3.0, 4.0}));
  a->SetTime(0.75);
  logger.Publish(*a);
  const SignalLog& log = logger.GetLog(*a);
  ASSERT_EQ(log.num_samples(), 2);
  EXPECT_EQ(log.times(), (std::vector<double>{0.5, 0.75}));
  Matrix expected(2, 2);
  expected << 1, 3,
              2, 4;
  EXPECT_EQ(Matrix(log.values()), expected);  // one column per sample
  EXPECT_EQ(Vector(log.value(1)), Vec({3.0, 4.0}));
  EXPECT_TRUE(logger.GetLog(*b).empty());  // other contexts have their own log
  auto c = a->Clone();
  EXPECT_EQ(logger.GetLog(*c).num_samples(), 2);
  logger.GetMutableLog(*a).Clear();
  EXPECT_TRUE(logger.GetLog(*a).empty());
  EXPECT_EQ(logger.GetLog(*c).num_samples(), 2);  // the clone kept its copy
}

TEST(SignalLogger, WritesCsvAtomicallyWithFullPrecision) {
  SignalLog log(2);
  log.Append(0.0, Vec({0.1, -1.0 / 3.0}));
  log.Append(0.001, Vec({1e-300, 2.5}));
  const fs::path dir = FreshDir("csv");
  const fs::path path = dir / "out.csv";
  log.WriteCsv(path.string(), {"a", "b"});
  EXPECT_EQ(ReadFile(path),
            "time,a,b\n"
            "0,0.10000000000000001,-0.33333333333333331\n"
            "0.001,1e-300,2.5\n");
  // Values read back exactly.
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  double t, a, b;
  char comma;
  std::istringstream(line) >> t >> comma >> a >> comma >> b;
  EXPECT_EQ(a, 0.1);
  EXPECT_EQ(b, -1.0 / 3.0);
  // Default names, and a name for the time column; overwriting replaces the file.
  log.WriteCsv(path.string());
  EXPECT_THAT(ReadFile(path), ::testing::StartsWith("time,u0,u1\n"));
  log.WriteCsv(path.string(), {"t", "x", "y"});
  EXPECT_THAT(ReadFile(path), ::testing::StartsWith("t,x,y\n"));
  // No temporary file left behind.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(SignalLogger, CsvErrorsNameThePath) {
  SignalLog log(2);
  log.Append(0.0, Vec({1.0, 2.0}));
  const std::string missing = "/nonexistent_blockwork_dir/sub/out.csv";
  EXPECT_THAT(ErrorOf([&] { log.WriteCsv(missing); }),
              HasSubstr("SignalLog::WriteCsv: cannot write '" + missing + "'"));
  EXPECT_THAT(ErrorOf([&] { log.WriteCsv("x.csv", {"only_one"}); }),
              HasSubstr("SignalLog::WriteCsv('x.csv'): 1 column names for a log of size 2; expected 2 (value "
                        "columns) or 3 (with the time column)"));
  EXPECT_FALSE(fs::exists("x.csv"));
  EXPECT_THAT(ErrorOf([&] { log.Append(1.0, Vec({1.0})); }),
              HasSubstr("SignalLog::Append: value of size 1 in a log of size 2"));
}

TEST(SignalLogger, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { SignalLogger(0, "log"); }),
              HasSubstr("SignalLogger 'log': parameter 'size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { SignalLogger(1, 0.0, 0.0, "log"); }),
              HasSubstr("SignalLogger 'log': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { SignalLogger(1, 0.1, -0.1, "log"); }),
              HasSubstr("SignalLogger 'log': parameter 'offset' is -0.1; expected a finite value >= 0"));
}

// x' = 1, x(0) = 0 (x = t), logged at a fixed rate and at every step.
struct RampDiagram {
  std::unique_ptr<Diagram> diagram;
  const SignalLogger* rate;
  const SignalLogger* step;
};

RampDiagram MakeRamp(double period) {
  DiagramBuilder b("d");
  auto* one = b.AddSystem<TimeFunctionSource>(1, [](double, VectorRef y) { y[0] = 1.0; }, "one");
  auto* x = b.AddSystem<Integrator>(1, "x");
  auto* rate = b.AddSystem<SignalLogger>(1, period, 0.0, "rate");
  auto* step = b.AddSystem<SignalLogger>(1, "step");
  b.Connect(one->get_output_port(), x->get_input_port());
  b.Connect(x->get_output_port(), rate->get_input_port());
  b.Connect(x->get_output_port(), step->get_input_port());
  return {b.Build(), rate, step};
}

TEST(SignalLogger, FixedRateLogsExactSampleTimesWithoutDrift) {
  // 0.001 is not a binary fraction: adding it 10000 times drifts by ~1e-13,
  // far more than DOUBLE_EQ's 4 ulps, so only k * period passes.
  const double period = 0.001;
  RampDiagram r = MakeRamp(period);
  Simulator sim(*r.diagram);
  sim.AdvanceTo(10.0 + 0.5 * period);
  const SignalLog& log = r.rate->GetLog(sim.get_context());
  ASSERT_EQ(log.num_samples(), 10001);
  for (int k = 0; k <= 10000; ++k) {
    ASSERT_DOUBLE_EQ(log.times()[k], k * period) << "k = " << k;
    ASSERT_NEAR(log.value(k)[0], k * period, 1e-9) << "k = " << k;  // x = t
  }
}

TEST(SignalLogger, PerStepLogsEveryStepInOrder) {
  RampDiagram r = MakeRamp(0.1);
  Simulator sim(*r.diagram);
  sim.AdvanceTo(2.0);
  const SignalLog& log = r.step->GetLog(sim.get_context());
  ASSERT_GE(log.num_samples(), 2);
  EXPECT_EQ(log.times().front(), 0.0);
  EXPECT_EQ(log.times().back(), 2.0);
  for (int k = 1; k < log.num_samples(); ++k) EXPECT_LT(log.times()[k - 1], log.times()[k]);  // no duplicates
  for (int k = 0; k < log.num_samples(); ++k) EXPECT_NEAR(log.value(k)[0], log.times()[k], 1e-9);
  EXPECT_EQ(log.num_samples(), sim.stats().steps + 1);  // t0, then one record per step
}

TEST(LogVectorOutput, AddsAndWiresALoggerInOneLine) {
  DiagramBuilder b("d");
  auto* one = b.AddSystem<TimeFunctionSource>(1, [](double, VectorRef y) { y[0] = 1.0; }, "one");
  auto* x = b.AddSystem<Integrator>(Vec({2.0, -1.0}).head(1), "x");
  b.Connect(one->get_output_port(), x->get_input_port());
  SignalLogger* every_step = LogVectorOutput(x->get_output_port(), b);
  SignalLogger* sampled = LogVectorOutput(x->get_output_port(), b, 0.25);
  EXPECT_EQ(every_step->name(), "x_y_log");
  EXPECT_EQ(sampled->name(), "x_y_log2");  // the first name is taken
  EXPECT_TRUE(every_step->per_step());
  EXPECT_EQ(sampled->period(), 0.25);
  ASSERT_NE(b.GetConnectedSource(sampled->get_input_port()), nullptr);
  EXPECT_EQ(b.GetConnectedSource(sampled->get_input_port()), &x->get_output_port());
  auto diagram = b.Build();
  Simulator sim(*diagram);
  sim.AdvanceTo(1.0);
  // x = 2 + t, sampled at 0, 0.25, ..., 1: the data as Eigen matrices.
  const SignalLog& log = sampled->GetLog(sim.get_context());
  ASSERT_EQ(log.num_samples(), 5);
  const Vector t = log.sample_times();
  const Matrix values = log.values();
  ASSERT_EQ(values.rows(), 1);
  for (int k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(t[k], 0.25 * k);
    EXPECT_NEAR(values(0, k), 2.0 + 0.25 * k, 1e-9);
  }
  EXPECT_EQ(every_step->GetLog(sim.get_context()).num_samples(), sim.stats().steps + 1);
}

TEST(LogVectorOutput, ErrorsLeaveTheBuilderAsItWas) {
  DiagramBuilder b("d");
  DiagramBuilder other("other");
  auto* x = other.AddSystem<Integrator>(1, "x");
  EXPECT_THAT(ErrorOf([&] { LogVectorOutput(x->get_output_port(), b); }),
              HasSubstr("LogVectorOutput: output port 'y' of system 'x' is not in builder 'd'"));
  EXPECT_FALSE(b.HasSystem("x_y_log"));
  auto* own = b.AddSystem<Integrator>(1, "x");
  // Another system of the same name is not the port's system.
  EXPECT_THAT(ErrorOf([&] { LogVectorOutput(x->get_output_port(), b); }), HasSubstr("is not in builder 'd'"));
  EXPECT_THAT(ErrorOf([&] { LogVectorOutput(own->get_output_port(), b, -1.0); }),
              HasSubstr("LogVectorOutput 'x_y_log': parameter 'period' is -1; expected 0 (every step) or a finite "
                        "period > 0"));
  EXPECT_EQ(b.GetSystemNames(), std::vector<std::string>{"x"});
}

}  // namespace
}  // namespace blockwork
