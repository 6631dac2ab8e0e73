// Registry entries of the blocks in blocks/linear/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/linear/affine_system.h>
#include <blockwork/blocks/linear/linear_system.h>
#include <blockwork/blocks/linear/transfer_function.h>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

// A, B, C and D of a state-space entry: A, B, C all given (n >= 1) or none
// of them (n = 0, a static map that needs D); D defaults to zeros.
AffineMatrices StateSpace(const BlockArguments& a) {
  AffineMatrices m;
  const bool any = a.has("A") || a.has("B") || a.has("C");
  if (any) {
    for (const char* key : {"A", "B", "C"})
      if (!a.has(key)) a.Fail(key, "is missing (give A, B and C together, or only D for a static map)");
    m.A = a.matrix("A");
    m.B = a.matrix("B");
    m.C = a.matrix("C");
    m.D = a.has("D") ? a.matrix("D") : Matrix::Zero(m.C.rows(), m.B.cols());
  } else {
    if (!a.has("D")) a.Fail("D", "is missing (give A, B and C, or D alone for a static map)");
    m.D = a.matrix("D");
    m.A = Matrix(0, 0);
    m.B = Matrix(0, m.D.cols());
    m.C = Matrix(m.D.rows(), 0);
  }
  return m;
}

Vector OptionalVector(const BlockArguments& a, const std::string& key) {
  return a.has(key) ? a.vector(key) : Vector();
}

std::vector<Spec> StateSpaceSpecs(bool affine) {
  std::vector<Spec> specs = {
      Spec::OptionalMatrix("A", "state matrix, n x n (with B and C; omit all three for y = D u)"),
      Spec::OptionalMatrix("B", "input matrix, n x m"), Spec::OptionalMatrix("C", "output matrix, p x n"),
      Spec::OptionalMatrix("D", "feedthrough matrix, p x m (default zeros)")};
  if (affine) {
    specs.push_back(Spec::Optional("f0", "constant term of the state equation, size n (default zeros)"));
    specs.push_back(Spec::Optional("y0", "constant term of the output, size p (default zeros)"));
  }
  specs.push_back(Spec::Optional("x0", "initial state, size n (default zeros)"));
  specs.push_back(Spec::Optional("period", "sample period > 0: discrete (absent or 0: continuous)"));
  return specs;
}

// dx/dt = -x + u, y = x: Describe lists the ports of this example.
ParameterMap StateSpaceExample() { return {{"A", {1, 1, -1}}, {"B", {1, 1, 1}}, {"C", {1, 1, 1}}}; }

// The saver of a state-space entry: A, B, C, x0 (and f0 for an affine one)
// when there is a state, D, y0 (affine) and the period. A static map (n = 0)
// has only D (and y0): its factory takes A, B, C together or not at all.
void SaveStateSpace(const internal::AffineSystemBase& b, bool affine, BlockRecipe& r) {
  if (b.state_size() > 0) {
    r.numbers["A"] = MatrixParameter(b.A());
    r.numbers["B"] = MatrixParameter(b.B());
    r.numbers["C"] = MatrixParameter(b.C());
    r.numbers["x0"] = VectorParameter(b.x0());
    if (affine) r.numbers["f0"] = VectorParameter(b.f0());
  }
  r.numbers["D"] = MatrixParameter(b.D());
  if (affine) r.numbers["y0"] = VectorParameter(b.y0());
  r.numbers["period"] = {b.period()};
}

void SaveLinear(const LinearSystem& b, BlockRecipe& r) { SaveStateSpace(b, false, r); }
void SaveAffine(const AffineSystem& b, BlockRecipe& r) { SaveStateSpace(b, true, r); }

void SaveTransferFunction(const TransferFunction& b, BlockRecipe& r) {
  // Normalized (den[0] = 1, num padded): the factory normalizes them to the same bits.
  r.numbers["num"] = VectorParameter(b.num());
  r.numbers["den"] = VectorParameter(b.den());
  r.numbers["period"] = {b.period()};
}

}  // namespace

void RegisterLinearBlocks(BlockRegistry& registry) {
  registry.Register(
      "linear_system",
      BlockType::SavedAs<LinearSystem>(
          {"dx/dt = A x + B u (or x[k+1] = A x[k] + B u[k] with 'period'), y = C x + D u",
           StateSpaceSpecs(false),
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             const AffineMatrices m = StateSpace(a);
             return std::make_unique<LinearSystem>(m.A, m.B, m.C, m.D, a.scalar("period", 0.0), a.name(),
                                                   OptionalVector(a, "x0"));
           },
           StateSpaceExample()},
          SaveLinear));
  registry.Register(
      "affine_system",
      BlockType::SavedAs<AffineSystem>(
          {"dx/dt = A x + B u + f0 (or x[k+1] = ... with 'period'), y = C x + D u + y0",
           StateSpaceSpecs(true),
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             const AffineMatrices m = StateSpace(a);
             return std::make_unique<AffineSystem>(m.A, m.B, OptionalVector(a, "f0"), m.C, m.D,
                                                   OptionalVector(a, "y0"), a.scalar("period", 0.0),
                                                   a.name(), OptionalVector(a, "x0"));
           },
           StateSpaceExample()},
          SaveAffine));
  registry.Register(
      "transfer_function",
      BlockType::SavedAs<TransferFunction>(
          {"y = num(s)/den(s) u (or num(z)/den(z) with 'period'), SISO and proper",
           {Spec::Required("num", "numerator coefficients, descending powers"),
            Spec::Required("den", "denominator coefficients, descending powers, leading one non-zero"),
            Spec::Optional("period", "sample period > 0: discrete in z (absent or 0: continuous in s)")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<TransferFunction>(a.vector("num"), a.vector("den"),
                                                       a.scalar("period", 0.0), a.name());
           },
           {{"num", {1}}, {"den", {1, 1}}}},
          SaveTransferFunction));
}

}  // namespace blockwork::internal
