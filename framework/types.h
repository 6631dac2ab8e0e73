// Basic types shared by the whole framework: vector aliases, type-safe port
// and parameter indices, feedthrough declarations and the error type.
#pragma once

#include <Eigen/Core>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

/// blockwork: block diagrams of typed ports, contexts that hold everything
/// that changes, and a SUNDIALS simulator (docs/framework.md).
namespace blockwork {

/// A dynamic-size column vector of doubles.
using Vector = Eigen::VectorXd;
/// A dynamic-size matrix of doubles.
using Matrix = Eigen::MatrixXd;
/// Writable view on a contiguous vector (an output buffer, a derivative segment).
using VectorRef = Eigen::Ref<Eigen::VectorXd>;
/// Read-only view on a vector owned by someone else (an input, a state segment).
using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;
/// Writable view on a vector owned by someone else (a context's state).
using VectorMap = Eigen::Map<Eigen::VectorXd>;

/// All user-facing validation errors are thrown as this type; the message
/// names the system, the port and what was expected.
class Error : public std::runtime_error {
 public:
  /// An error with this message.
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// An integer index that cannot be mixed up with an index of another kind:
/// an InputPortIndex is not an OutputPortIndex. Converts to int implicitly
/// (to index arrays), constructs from int only explicitly.
template <class Tag>
class TypeSafeIndex {
 public:
  /// An invalid index (-1).
  constexpr TypeSafeIndex() = default;
  /// The index `value`.
  constexpr explicit TypeSafeIndex(int value) : value_(value) {}
  /// No conversion from an index of another kind.
  template <class Other>
  TypeSafeIndex(TypeSafeIndex<Other>) = delete;
  /// The index as an int, to index arrays.
  constexpr operator int() const { return value_; }
  /// Whether the index is >= 0 (a default-constructed one is not).
  constexpr bool is_valid() const { return value_ >= 0; }
  /// Equal indices of the same kind.
  constexpr bool operator==(TypeSafeIndex other) const { return value_ == other.value_; }
  /// Different indices of the same kind.
  constexpr bool operator!=(TypeSafeIndex other) const { return value_ != other.value_; }

 private:
  int value_{-1};
};

/// The index of an input port of a system.
using InputPortIndex = TypeSafeIndex<struct InputPortTag>;
/// The index of an output port of a system.
using OutputPortIndex = TypeSafeIndex<struct OutputPortTag>;
/// The index of a numeric parameter of a leaf.
using ParameterIndex = TypeSafeIndex<struct ParameterTag>;
/// The index of an abstract state of a leaf.
using AbstractStateIndex = TypeSafeIndex<struct AbstractStateTag>;
/// The index of a cache entry of a leaf.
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
  /// The output reads exactly these input ports.
  static Feedthrough On(std::vector<InputPortIndex> inputs) {
    return Feedthrough(false, std::move(inputs));
  }
  /// Whether the output reads every input port.
  bool all() const { return all_; }
  /// The input ports it reads, unless all().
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
