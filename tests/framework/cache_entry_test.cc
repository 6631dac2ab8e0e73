// Cache entries (computed once per evaluation, scheduled before the ports
// that read them) and state output ports (views of the continuous state).
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/leaf_system.h>
#include "support/error_of.h"
#include "support/evaluate.h"
#include "test_blocks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using ::testing::HasSubstr;
using test::ErrorOf;

// State x (2), input u (1). Cache "sum" = x0 + x1 (no inputs); cache
// "scaled" = sum * u (reads u, and "sum"). Outputs:
//   x     view of the state
//   sum   = sum                      (no feedthrough)
//   prod  = scaled                   (feedthrough from u, through the cache)
//   both  = sum + scaled             (feedthrough from u)
// Derivatives: ẋ = (-scaled, -sum). Counts cache computations (a test-only
// mutable counter; blocks hold no changing data otherwise).
struct Shared {
  double x0, x1;
};
class CachedBlock : public LeafSystem {
 public:
  explicit CachedBlock(std::string name = "cached") : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", 1);
    DeclareContinuousState(Vector::Constant(2, 1.0));
    sum_ = DeclareCacheEntry<double>("sum", Feedthrough::None(), &CachedBlock::CalcSum);
    scaled_ = DeclareCacheEntry<double>("scaled", Feedthrough::On({u_}), &CachedBlock::CalcScaled, {sum_});
    x_ = DeclareStateOutputPort("x", 0, 2);
    sum_out_ = DeclareVectorOutputPort("sum", 1, Feedthrough::None(), &CachedBlock::CalcSumOut, {sum_});
    prod_ = DeclareVectorOutputPort("prod", 1, Feedthrough::None(), &CachedBlock::CalcProd, {scaled_});
    both_ = DeclareVectorOutputPort("both", 1, Feedthrough::None(), &CachedBlock::CalcBoth, {sum_, scaled_});
  }
  mutable int sum_calls = 0, scaled_calls = 0;
  InputPortIndex u_;
  CacheIndex sum_, scaled_;
  OutputPortIndex x_, sum_out_, prod_, both_;

 private:
  void CalcSum(const Context& c, double& v) const {
    ++sum_calls;
    v = c.continuous_state()(0) + c.continuous_state()(1);
  }
  void CalcScaled(const Context& c, double& v) const {
    ++scaled_calls;
    v = c.cache<double>(sum_) * c.input(u_)(0);
  }
  void CalcSumOut(const Context& c, VectorRef y) const { y(0) = c.cache<double>(sum_); }
  void CalcProd(const Context& c, VectorRef y) const { y(0) = c.cache<double>(scaled_); }
  void CalcBoth(const Context& c, VectorRef y) const { y(0) = c.cache<double>(sum_) + c.cache<double>(scaled_); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot(0) = -c.cache<double>(scaled_);
    xdot(1) = -c.cache<double>(sum_);
  }
};

TEST(CacheEntry, FeedthroughOfAPortIncludesWhatItsCachesRead) {
  CachedBlock b;
  EXPECT_FALSE(b.get_output_port(b.sum_out_).HasDirectFeedthrough(b.u_));
  EXPECT_TRUE(b.get_output_port(b.prod_).HasDirectFeedthrough(b.u_));
  EXPECT_TRUE(b.get_output_port(b.both_).HasDirectFeedthrough(b.u_));
  EXPECT_FALSE(b.get_output_port(b.x_).HasDirectFeedthrough(b.u_));
  // A port lists the caches it reads with their prerequisites, ascending.
  ASSERT_EQ(internal::PortAccess::caches(b.get_output_port(b.prod_)).size(), 2u);
  EXPECT_EQ(internal::PortAccess::caches(b.get_output_port(b.prod_))[0], b.sum_);
  EXPECT_EQ(internal::PortAccess::caches(b.get_output_port(b.prod_))[1], b.scaled_);
  EXPECT_EQ(internal::LeafSystemAccess::cache_entries(b)[b.scaled_].inputs, std::vector<InputPortIndex>{b.u_});
}

TEST(CacheEntry, OnItsOwnContextAPortComputesOnlyTheCachesItReads) {
  CachedBlock b;
  auto ctx = b.CreateDefaultContext();
  ctx->get_mutable_continuous_state() << 2.0, 3.0;
  // u is not fixed: "sum" does not read it, so this works...
  EXPECT_DOUBLE_EQ(b.get_output_port(b.sum_out_).Eval(*ctx)(0), 5.0);
  EXPECT_EQ(b.sum_calls, 1);
  EXPECT_EQ(b.scaled_calls, 0);
  // ... and "prod" names the missing input.
  EXPECT_THAT(ErrorOf([&] { b.get_output_port(b.prod_).Eval(*ctx); }), HasSubstr("input port 'u'"));
  ctx->FixInputPortValue(b.u_, Vector::Constant(1, 4.0));
  EXPECT_DOUBLE_EQ(b.get_output_port(b.prod_).Eval(*ctx)(0), 20.0);
  EXPECT_DOUBLE_EQ(b.get_output_port(b.both_).Eval(*ctx)(0), 25.0);
  // Derivatives on the block's own context compute the caches first.
  ctx->get_mutable_continuous_state() << 1.0, -4.0;
  const Vector xdot = test::Derivatives(b, *ctx);
  EXPECT_DOUBLE_EQ(xdot(0), 12.0);  // -(1 - 4) * 4
  EXPECT_DOUBLE_EQ(xdot(1), 3.0);
}

TEST(CacheEntry, StateOutputPortIsAViewOfTheState) {
  CachedBlock b;
  auto ctx = b.CreateDefaultContext();
  ctx->get_mutable_continuous_state() << 7.0, 8.0;
  EXPECT_EQ(internal::ContextAccess::output_buffer(*ctx, b.x_).data(), ctx->continuous_state().data());
  EXPECT_TRUE(internal::PortAccess::is_state_view(b.get_output_port(b.x_)));
  EXPECT_EQ(b.get_output_port(b.x_).Eval(*ctx), (Vector(2) << 7.0, 8.0).finished());
}

// source (u = 4) -> cached.u ; cached.prod -> gain(2) ; cached.x (view) -> lag.u
struct Loop {
  std::unique_ptr<Diagram> diagram;
  const CachedBlock* block;
  const LeafSystem* gain;
};
Loop MakeLoop() {
  DiagramBuilder b("loop");
  auto* cached = b.AddSystem<CachedBlock>();
  auto* gain = b.AddSystem<test::TestGain>("gain", 1, 2.0);
  auto* lag = b.AddSystem<test::TestLag>("lag", 2, -1.0, 0.0);
  b.Connect(cached->get_output_port("prod"), gain->get_input_port());
  b.Connect(cached->get_output_port("x"), lag->get_input_port("u"));
  b.ExportInput(cached->get_input_port("u"), "u");
  b.ExportOutput(gain->get_output_port(), "y");
  b.ExportOutput(cached->get_output_port("x"), "x");
  Loop l;
  l.block = cached;
  l.gain = gain;
  l.diagram = b.Build();
  return l;
}

TEST(CacheEntry, ADiagramComputesEachCacheOncePerEvaluationBeforeItsReaders) {
  Loop l = MakeLoop();
  auto ctx = l.diagram->CreateDefaultContext();
  ctx->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 4.0));
  auto& leaf_ctx = ctx->GetMutableSubsystemContext(*l.block);
  leaf_ctx.get_mutable_continuous_state() << 2.0, 3.0;
  internal::SystemAccess::CalcAllOutputs(*l.diagram, *ctx);
  EXPECT_EQ(l.block->sum_calls, 1);  // read by three ports and a cache, computed once
  EXPECT_EQ(l.block->scaled_calls, 1);
  EXPECT_DOUBLE_EQ(internal::ContextAccess::output_buffer(*ctx, OutputPortIndex(0))(0), 40.0);  // 2 * (2 + 3) * 4
  // The exported view is the leaf's state itself.
  EXPECT_EQ(internal::ContextAccess::output_buffer(*ctx, OutputPortIndex(1)).data(), leaf_ctx.continuous_state().data());

  // The derivatives see this evaluation's caches: change the state, and both
  // the cached block and the lag (fed by the view) follow.
  leaf_ctx.get_mutable_continuous_state() << 1.0, 1.0;
  Vector xdot(4);
  l.diagram->CalcTimeDerivatives(*ctx, xdot);
  EXPECT_EQ(l.block->sum_calls, 2);
  EXPECT_EQ(l.block->scaled_calls, 2);
  EXPECT_DOUBLE_EQ(xdot(0), -8.0);  // -(1 + 1) * 4
  EXPECT_DOUBLE_EQ(xdot(1), -2.0);
  EXPECT_DOUBLE_EQ(xdot(2), 1.0);  // lag: -0 + x0 of the cached block
  EXPECT_DOUBLE_EQ(xdot(3), 1.0);

  // State views are not computed, so the schedule leaves them out.
  for (const internal::DiagramAccess::FlatPort& p : internal::DiagramAccess::schedule(*l.diagram))
    EXPECT_FALSE(internal::PortAccess::is_state_view(l.diagram->leaves()[p.leaf]->get_output_port(OutputPortIndex(p.port))));
  EXPECT_EQ(internal::DiagramAccess::schedule(*l.diagram).size(), 5u);  // sum, prod, both, gain.y, lag.y
}

TEST(CacheEntry, AnAlgebraicLoopThroughACacheNamesIt) {
  DiagramBuilder b("loop");
  auto* cached = b.AddSystem<CachedBlock>();
  auto* gain = b.AddSystem<test::TestGain>("gain", 1, 2.0);
  b.Connect(cached->get_output_port("prod"), gain->get_input_port());
  b.Connect(gain->get_output_port(), cached->get_input_port("u"));
  const std::string msg = ErrorOf([&] { b.Build(); });
  EXPECT_THAT(msg, HasSubstr("algebraic loop"));
  EXPECT_THAT(msg, HasSubstr("gain.y0"));
  EXPECT_THAT(msg, HasSubstr("cached.u"));
}

class BadCacheUse : public LeafSystem {
 public:
  enum class What { kUndeclaredCache, kDuplicateName, kBadInput, kStateRange };
  explicit BadCacheUse(What what) : LeafSystem("bad") {
    auto u = DeclareInputPort("u", 1);
    DeclareContinuousState(Vector::Zero(2));
    auto c = DeclareCacheEntry<double>("c", Feedthrough::None(), &BadCacheUse::Calc);
    switch (what) {
      case What::kUndeclaredCache:
        DeclareVectorOutputPort("y", 1, Feedthrough::None(), &BadCacheUse::Out, {CacheIndex(int(c) + 1)});
        break;
      case What::kDuplicateName:
        DeclareCacheEntry<double>("c", Feedthrough::On({u}), &BadCacheUse::Calc);
        break;
      case What::kBadInput:
        DeclareCacheEntry<double>("d", Feedthrough::On({InputPortIndex(3)}), &BadCacheUse::Calc);
        break;
      case What::kStateRange:
        DeclareStateOutputPort("x", 1, 2);
        break;
    }
  }
  void Calc(const Context&, double& v) const { v = 1.0; }
  void Out(const Context&, VectorRef y) const { y(0) = 1.0; }
};

TEST(CacheEntry, BadDeclarationsNameTheBlockAndWhatIsWrong) {
  using W = BadCacheUse::What;
  EXPECT_THAT(ErrorOf([] { BadCacheUse b(W::kUndeclaredCache); }),
              HasSubstr("output port 'y' of system 'bad' reads cache entry index 1, but the system has 1 cache"));
  EXPECT_THAT(ErrorOf([] { BadCacheUse b(W::kDuplicateName); }),
              HasSubstr("system 'bad' already has a cache entry 'c'"));
  EXPECT_THAT(ErrorOf([] { BadCacheUse b(W::kBadInput); }),
              HasSubstr("cache entry 'd' of system 'bad' declares feedthrough from input index 3"));
  EXPECT_THAT(ErrorOf([] { BadCacheUse b(W::kStateRange); }),
              HasSubstr("output port 'x' of system 'bad' shows continuous state [1, 3), but the system has 2"));
}

TEST(CacheEntry, ReadingAnUnknownIndexOrTheWrongTypeThrows) {
  CachedBlock b;
  auto ctx = b.CreateDefaultContext();
  EXPECT_THAT(ErrorOf([&] { ctx->cache<double>(CacheIndex(5)); }),
              HasSubstr("system 'cached' has no cache entry with index 5 (it has 2)"));
  EXPECT_THAT(ErrorOf([&] { ctx->cache<int>(b.sum_); }),
              HasSubstr("cache entry 'sum' of system 'cached' was read as a different type"));
}

// A cache entry with members shown as ports: v = (u, 2u), a = u + t.
struct Shown {
  double a{0.0};
  Eigen::Vector2d v{Eigen::Vector2d::Zero()};
};
class ShowsCache : public LeafSystem {
 public:
  ShowsCache() : LeafSystem("shows") {
    u_ = DeclareInputPort("u", 1);
    c_ = DeclareCacheEntry<Shown>("shown", Feedthrough::On({u_}), &ShowsCache::Calc);
    v_ = DeclareCacheOutputPort("v", c_, &Shown::v);
    a_ = DeclareCacheOutputPort("a", c_, &Shown::a);
  }
  InputPortIndex u_;
  CacheIndex c_;
  OutputPortIndex v_, a_;

 private:
  void Calc(const Context& c, Shown& s) const {
    s.v << c.input(u_)(0), 2.0 * c.input(u_)(0);
    s.a = c.input(u_)(0) + c.time();
  }
};

TEST(CacheEntry, ACacheOutputPortIsAViewOfAMember) {
  ShowsCache b;
  EXPECT_EQ(b.get_output_port(b.v_).size(), 2);
  EXPECT_EQ(b.get_output_port(b.a_).size(), 1);
  EXPECT_TRUE(b.get_output_port(b.v_).HasDirectFeedthrough(b.u_));  // through the cache entry
  EXPECT_TRUE(internal::PortAccess::is_view(b.get_output_port(b.v_)));
  auto ctx = b.CreateDefaultContext();
  ctx->FixInputPortValue(b.u_, Vector::Constant(1, 3.0));
  ctx->SetTime(0.5);
  // On the block's own context CalcOutput computes the entry, then copies.
  EXPECT_EQ(b.get_output_port(b.v_).Eval(*ctx), (Vector(2) << 3.0, 6.0).finished());
  EXPECT_DOUBLE_EQ(b.get_output_port(b.a_).Eval(*ctx)(0), 3.5);
  // The buffers are the members of the context's value.
  const Shown& value = ctx->cache<Shown>(b.c_);
  EXPECT_EQ(internal::ContextAccess::output_buffer(*ctx, b.v_).data(), value.v.data());
  EXPECT_EQ(internal::ContextAccess::output_buffer(*ctx, b.a_).data(), &value.a);

  // In a diagram the readers see this evaluation's value; the views are not scheduled.
  DiagramBuilder d("d");
  auto* shows = d.AddSystem<ShowsCache>();
  auto* gain = d.AddSystem<test::TestGain>("gain", 2, 10.0);
  d.Connect(shows->get_output_port("v"), gain->get_input_port());
  d.ExportInput(shows->get_input_port("u"), "u");
  d.ExportOutput(gain->get_output_port(), "y");
  auto diagram = d.Build();
  auto dc = diagram->CreateDefaultContext();
  dc->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, -1.0));
  internal::SystemAccess::CalcAllOutputs(*diagram, *dc);
  EXPECT_EQ(Vector(internal::ContextAccess::output_buffer(*dc, OutputPortIndex(0))), (Vector(2) << -10.0, -20.0).finished());
  EXPECT_EQ(internal::DiagramAccess::schedule(*diagram).size(), 1u);  // gain.y only
}

class BadCacheView : public LeafSystem {
 public:
  BadCacheView() : LeafSystem("badview") {
    auto c = DeclareCacheEntry<double>("d", Feedthrough::None(), &BadCacheView::Calc);
    DeclareCacheOutputPort("v", c, &Shown::v);  // the entry holds a double, not a Shown
  }
  void Calc(const Context&, double& v) const { v = 0.0; }
};

TEST(CacheEntry, ACacheOutputPortOfTheWrongTypeIsRefused) {
  EXPECT_THAT(ErrorOf([] { BadCacheView b; }),
              HasSubstr("output port 'v' of system 'badview' names a member of a different type than cache entry 'd'"));
}

class ShowsParameter : public LeafSystem {
 public:
  explicit ShowsParameter(bool bad = false) : LeafSystem("param") {
    k_ = DeclareNumericParameter("k", (Vector(2) << 1.0, 2.0).finished());
    y_ = DeclareParameterOutputPort("y", bad ? ParameterIndex(1) : k_);
  }
  ParameterIndex k_;
  OutputPortIndex y_;
};

TEST(CacheEntry, AParameterOutputPortIsAViewOfTheParameter) {
  ShowsParameter b;
  EXPECT_TRUE(internal::PortAccess::is_parameter_view(b.get_output_port(b.y_)));
  EXPECT_TRUE(b.get_output_port(b.y_).feedthrough().empty());
  auto ctx = b.CreateDefaultContext();
  EXPECT_EQ(internal::ContextAccess::output_buffer(*ctx, b.y_).data(), ctx->numeric_parameter(b.k_).data());
  ctx->get_mutable_numeric_parameter(b.k_) << 5.0, 6.0;  // a sweep: seen without evaluating
  EXPECT_EQ(Vector(internal::ContextAccess::output_buffer(*ctx, b.y_)), (Vector(2) << 5.0, 6.0).finished());
  EXPECT_EQ(b.get_output_port(b.y_).Eval(*ctx), (Vector(2) << 5.0, 6.0).finished());
  EXPECT_THAT(ErrorOf([] { ShowsParameter bad(true); }),
              HasSubstr("output port 'y' of system 'param' shows parameter index 1, but the system has 1"));
}

TEST(CacheEntry, EachContextHasItsOwnCacheStorage) {
  Loop l = MakeLoop();
  auto a = l.diagram->CreateDefaultContext();
  auto c = a->Clone();
  a->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 1.0));
  c->FixInputPortValue(InputPortIndex(0), Vector::Constant(1, 10.0));
  internal::SystemAccess::CalcAllOutputs(*l.diagram, *a);
  internal::SystemAccess::CalcAllOutputs(*l.diagram, *c);
  EXPECT_DOUBLE_EQ(a->GetSubsystemContext(*l.block).cache<double>(l.block->scaled_), 2.0);
  EXPECT_DOUBLE_EQ(c->GetSubsystemContext(*l.block).cache<double>(l.block->scaled_), 20.0);
}

}  // namespace
}  // namespace blockwork
