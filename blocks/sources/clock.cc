#include <blockwork/blocks/sources/clock.h>

namespace blockwork {

namespace {
// A named function, not a lambda: IsClock recognizes it as the target of a
// source's std::function.
void WriteTime(double t, VectorRef y) { y[0] = t; }
using WriteTimeFn = void (*)(double, VectorRef);
}  // namespace

std::unique_ptr<TimeFunctionSource> MakeClock(std::string name) {
  return std::make_unique<TimeFunctionSource>(1, TimeFunctionSource::WritingFunction(&WriteTime),
                                              std::move(name));
}

bool IsClock(const TimeFunctionSource& source) {
  const WriteTimeFn* target = source.writing_function().target<WriteTimeFn>();
  return target != nullptr && *target == &WriteTime && source.size() == 1 && source.time_breakpoints().empty();
}

}  // namespace blockwork
