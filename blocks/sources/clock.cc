#include <blockwork/blocks/sources/clock.h>

namespace blockwork {

std::unique_ptr<TimeFunctionSource> MakeClock(std::string name) {
  return std::make_unique<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = t; }), std::move(name));
}

}  // namespace blockwork
