#include <blockwork/blocks/sources/sine.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork {

Sine::Sine(const Vector& amplitude, const Vector& frequency, const Vector& phase, const Vector& bias,
           std::string name)
    : LeafSystem(std::move(name)), amplitude_(amplitude), frequency_(frequency), phase_(phase), bias_(bias) {
  const std::string kind = "Sine";
  if (amplitude_.size() == 0) block_checks::Throw(kind, this->name(), "amplitude", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "amplitude", static_cast<int>(amplitude_.size()));
  const int n = size();
  block_checks::CheckVectorSize(kind, this->name(), "frequency", frequency_, n);
  block_checks::CheckVectorSize(kind, this->name(), "phase", phase_, n);
  block_checks::CheckVectorSize(kind, this->name(), "bias", bias_, n);
  block_checks::CheckFinite(kind, this->name(), "amplitude", amplitude_);
  block_checks::CheckFinite(kind, this->name(), "frequency", frequency_);
  block_checks::CheckFinite(kind, this->name(), "phase", phase_);
  block_checks::CheckFinite(kind, this->name(), "bias", bias_);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &Sine::CalcY);
  ydot_ = DeclareVectorOutputPort("ydot", n, Feedthrough::None(), &Sine::CalcYdot);
  yddot_ = DeclareVectorOutputPort("yddot", n, Feedthrough::None(), &Sine::CalcYddot);
}

Sine::Sine(double amplitude, double frequency, double phase, double bias, int size, std::string name)
    : Sine(block_checks::Repeated("Sine", name, amplitude, size), block_checks::Repeated("Sine", name, frequency, size),
           block_checks::Repeated("Sine", name, phase, size), block_checks::Repeated("Sine", name, bias, size),
           name) {}

void Sine::CalcY(const Context& context, VectorRef y) const {
  const double t = context.time();
  for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = amplitude_[i] * std::sin(frequency_[i] * t + phase_[i]) + bias_[i];
}

void Sine::CalcYdot(const Context& context, VectorRef ydot) const {
  const double t = context.time();
  for (Eigen::Index i = 0; i < ydot.size(); ++i)
    ydot[i] = amplitude_[i] * frequency_[i] * std::cos(frequency_[i] * t + phase_[i]);
}

void Sine::CalcYddot(const Context& context, VectorRef yddot) const {
  const double t = context.time();
  for (Eigen::Index i = 0; i < yddot.size(); ++i)
    yddot[i] = -amplitude_[i] * frequency_[i] * frequency_[i] * std::sin(frequency_[i] * t + phase_[i]);
}

}  // namespace blockwork
