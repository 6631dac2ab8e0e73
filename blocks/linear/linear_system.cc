#include <blockwork/blocks/linear/linear_system.h>

namespace blockwork {

LinearSystem::LinearSystem(const Matrix& A, const Matrix& B, const Matrix& C, const Matrix& D, double period,
                           std::string name, const Vector& x0)
    : AffineSystemBase("LinearSystem", AffineMatrices{A, B, Vector(), C, D, Vector()}, period, std::move(name),
                       x0) {}

}  // namespace blockwork
