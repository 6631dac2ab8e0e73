// Basic types shared by the whole framework: vector aliases, type-safe port
// and parameter indices, feedthrough declarations and the error type.
#pragma once

#include <Eigen/Core>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace blockwork {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
/// Writable view on a contiguous vector (an output buffer, a derivative segment).
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
/// Read-only view on a vector owned by someone else (an input, a state segment).
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;
using VectorMap = Eigen::Map<Eigen::VectorXd>;

/// All user-facing validation errors are thrown as this type; the message
/// names the system, the port and what was expected.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// An integer index that cannot be mixed up with an index of another kind:
/// an InputPortIndex is not an OutputPortIndex. Converts to int implicitly
/// (to index arrays), constructs from int only explicitly.
template <class Tag>
class TypeSafeIndex {
 public:
  constexpr TypeSafeIndex() = default;
  constexpr explicit TypeSafeIndex(int value) : value_(value) {}
  template <class Other>
  TypeSafeIndex(TypeSafeIndex<Other>) = delete;  // no cross-kind conversion
  constexpr operator int() const { return value_; }
  constexpr bool is_valid() const { return value_ >= 0; }
  constexpr bool operator==(TypeSafeIndex other) const { return value_ == other.value_; }
  constexpr bool operator!=(TypeSafeIndex other) const { return value_ != other.value_; }

 private:
  int value_{-1};
};

using InputPortIndex = TypeSafeIndex<struct InputPortTag>;
using OutputPortIndex = TypeSafeIndex<struct OutputPortTag>;
using ParameterIndex = TypeSafeIndex<struct ParameterTag>;
using AbstractStateIndex = TypeSafeIndex<struct AbstractStateTag>;
using CacheIndex = TypeSafeIndex<struct CacheTag>;

/// Which input ports an output port reads directly (in the same evaluation,
/// not through the state). Required for every output port: nothing is assumed.
class Feedthrough {
 public:
  /// The output is a function of time, state and parameters only.
  static Feedthrough None() { return Feedthrough(false, {}); }
  /// The output reads every input port of the block.
  static Feedthrough All() { return Feedthrough(true, {}); }
  /// The output reads exactly these input ports.
  static Feedthrough On(std::initializer_list<InputPortIndex> inputs) {
    return Feedthrough(false, std::vector<InputPortIndex>(inputs));
  }
  static Feedthrough On(std::vector<InputPortIndex> inputs) {
    return Feedthrough(false, std::move(inputs));
  }
  bool all() const { return all_; }
  const std::vector<InputPortIndex>& inputs() const { return inputs_; }

 private:
  Feedthrough(bool all, std::vector<InputPortIndex> inputs)
      : all_(all), inputs_(std::move(inputs)) {}
  bool all_;
  std::vector<InputPortIndex> inputs_;
};

namespace internal {
/// A unique address per type: a cheap run-time type check without RTTI.
template <class T>
const void* TypeTag() {
  static const char tag = 0;
  return &tag;
}
}  // namespace internal

/// Direction of a zero crossing that triggers a witness function.
enum class CrossingDirection { kRising, kFalling, kBoth };

}  // namespace blockwork
