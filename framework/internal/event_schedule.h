// A system's events, flattened once when a Simulator is made: the periodic
// discrete updates, publishes and witnesses of every leaf in leaf order,
// then declaration order, with their next sample times; and the sorted time
// breakpoints. Sample times are offset + k * period, multiplied, never
// accumulated. Internal.
#pragma once

#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/system.h>

#include <cstddef>
#include <string>
#include <vector>

namespace blockwork::internal {

class EventSchedule {
 public:
  struct Update {
    int leaf;
    const DiscreteUpdateFn* update;
    LeafSystem::EventTiming timing;
    long k;       // index of the next sample
    double next;  // offset + k * period
  };
  struct Publish {
    int leaf;
    const ContextHandler* publish;
    LeafSystem::EventTiming timing;
    bool per_step;  // period 0: after every step (next is then +inf)
    long k;
    double next;
  };
  struct Witness {
    int leaf;
    const LeafSystem::WitnessDeclaration* declaration;
    const WitnessGuard* guard;
    const ContextHandler* handler;
    int direction;  // 1 rising, -1 falling, 0 both (SUNDIALS' root direction)
  };

  /// The events of `system`'s leaves (their periods, offsets and
  /// breakpoints were checked when the leaves declared them).
  explicit EventSchedule(const System& system);

  /// Every sample counter at its first sample at or after t0; the next
  /// breakpoint the first one after t0. Throws, naming the block, if a
  /// sample index would not fit a long (a period far too small for t0).
  void Reset(double t0);
  /// Throws, naming the block and the period, if a periodic event would fire
  /// more than `max_events` times in [t, t_final] (before anything runs).
  void CheckFirings(double t, double t_final, long max_events) const;
  /// The earliest next periodic update or breakpoint (and, without an
  /// integrator's dense output, the earliest periodic publish); +inf if none.
  double NextEventTime(bool with_dense_output) const;
  /// Moves past every breakpoint <= t; returns whether there was one.
  bool PassBreakpoints(double t);
  /// Counts the sample just taken at t: the next one is offset + (k + 1) *
  /// period. Throws, naming the block, if that rounds to t or before (the
  /// period is below the time resolution at t: the event would never end).
  void Advance(Update& u, double t) const;
  void Advance(Publish& p, double t) const;

  std::vector<Update>& updates() { return updates_; }
  std::vector<Publish>& publishes() { return publishes_; }
  const std::vector<Witness>& witnesses() const { return witnesses_; }
  /// The witnesses' directions, in order (for the integrator's root finding).
  std::vector<int> root_directions() const;
  bool has_periodic_publishes() const { return has_periodic_publishes_; }

 private:
  /// "periodic discrete update of block 'a/b' (period 0.1, offset 0)".
  std::string Describe(const char* kind, int leaf, const LeafSystem::EventTiming& timing) const;
  [[noreturn]] void ThrowStuck(const char* kind, int leaf, const LeafSystem::EventTiming& timing, double t) const;

  const std::vector<const LeafSystem*>& leaves_;
  std::vector<Update> updates_;
  std::vector<Publish> publishes_;
  std::vector<Witness> witnesses_;
  std::vector<double> breakpoints_;  // sorted, unique
  std::size_t next_breakpoint_{0};
  bool has_periodic_publishes_{false};
};

}  // namespace blockwork::internal
