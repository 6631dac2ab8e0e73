#include <blockwork/blocks/mux.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/demux.h>
#include <blockwork/framework/diagram_builder.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(Mux, Concatenates) {
  Mux m({1, 3, 2}, "mux");
  ASSERT_EQ(m.num_input_ports(), 3);
  EXPECT_EQ(m.get_input_port(m.u(1)).size(), 3);
  EXPECT_EQ(m.get_output_port().size(), 6);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(m.get_output_port().HasDirectFeedthrough(m.u(i)));
  auto ctx = m.CreateDefaultContext();
  ctx->FixInputPortValue(m.u(0), Vec({1.0}));
  ctx->FixInputPortValue(m.u(1), Vec({2.0, 3.0, 4.0}));
  ctx->FixInputPortValue(m.u(2), Vec({5.0, 6.0}));
  EXPECT_EQ(m.get_output_port().Eval(*ctx), Vec({1.0, 2.0, 3.0, 4.0, 5.0, 6.0}));
  Vector y(6);
  EXPECT_EQ(test::CountAllocations([&] { m.CalcOutput(*ctx, m.y(), y); }), 0);
}

TEST(Mux, RoundTripThroughDemux) {
  DiagramBuilder b("d");
  auto* a = b.AddSystem<Constant>(Vec({1.0, 2.0}), "a");
  auto* c = b.AddSystem<Constant>(Vec({3.0}), "c");
  auto* m = b.AddSystem<Mux>(std::vector<int>{2, 1}, "mux");
  auto* s = b.AddSystem<Demux>(3, std::vector<int>{1, 2}, "demux");
  b.Connect(a->get_output_port(), m->get_input_port(m->u(0)));
  b.Connect(c->get_output_port(), m->get_input_port(m->u(1)));
  b.Connect(m->get_output_port(), s->get_input_port());
  b.ExportOutput(s->get_output_port(s->y(0)), "first");
  b.ExportOutput(s->get_output_port(s->y(1)), "rest");
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  EXPECT_EQ(d->get_output_port("first").Eval(*ctx), Vec({1.0}));
  EXPECT_EQ(d->get_output_port("rest").Eval(*ctx), Vec({2.0, 3.0}));
}

TEST(Mux, RejectsBadSizes) {
  EXPECT_THAT(ErrorOf([] { Mux({}, "mux"); }),
              HasSubstr("Mux 'mux': parameter 'input_sizes' is empty; expected at least one size"));
  EXPECT_THAT(ErrorOf([] { Mux({2, 0}, "mux"); }),
              HasSubstr("Mux 'mux': parameter 'input_sizes' is [2, 0]; expected every size > 0"));
}

}  // namespace
}  // namespace blockwork
