// Clock: a source whose output is the simulated time.
//
//   input ports:  none
//   output ports: y (size 1), Feedthrough::None
//   state:        none
//   parameters:   none
//   equation:     y = t
//   throws:       an invalid block name
//
// Not a class of its own: the clock is a TimeFunctionSource
// (blocks/time_function_source.h) with the writing function y = t, which
// allocates nothing. The registry type `clock` builds the same.
#pragma once

#include <blockwork/blocks/time_function_source.h>

#include <memory>
#include <string>

namespace blockwork {

/// A TimeFunctionSource of size 1 whose output y is the time t (Simulink's
/// Clock). Throws blockwork::Error for an invalid name.
std::unique_ptr<TimeFunctionSource> MakeClock(std::string name = "clock");

/// True when `source` is a clock that MakeClock made (its writing function
/// is the clock's own, its size 1, no breakpoints): how the registry's
/// `clock` type tells a clock, which it can save, from any other
/// TimeFunctionSource, whose function it cannot.
bool IsClock(const TimeFunctionSource& source);

}  // namespace blockwork
