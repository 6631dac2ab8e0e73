// Switching functions of the sliding-mode laws. See switching.h.
#include <blockwork/blocks/robot/switching.h>

#include <cmath>

namespace blockwork::robot {

double SignFunction(SignMode mode, double nu, double eps_v) {
  if (mode == SignMode::kTanh) return std::tanh(nu / eps_v);
  return Sign(nu);
}

}  // namespace blockwork::robot
