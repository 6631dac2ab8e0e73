// Block registry: builds blocks from a type name and parameter maps, for
// text-file diagrams and language bindings.
//
//   auto k = MakeBlock("gain", "k", {{"k", {2.0}}, {"size", {3}}});
//   auto s = MakeBlock("adder", "sum", {{"size", {1}}}, {{"signs", "+-"}});
//
// Each type declares its parameters (name, numbers or string, required or
// optional); MakeBlock checks the maps against that declaration before the
// factory runs, so an unknown type lists the valid types, and a missing,
// unknown or wrongly-typed parameter is an error naming it and listing the
// valid ones. Numeric parameters are lists of doubles; integers (sizes,
// seeds) must be integral values.
//
// Primitive types: constant, gain, adder, integrator, mux, demux,
// saturation, range_stop, zero_order_hold, gaussian_noise, first_order_lag,
// product, signal_logger (BlockRegistry::Describe lists a type's parameters
// and ports). Other libraries add theirs with RegisterBlock (or
// BlockRegistry::Register); the robot blocks with RegisterRobotBlockTypes
// (blocks/robot/robot_block_types.h).
//
// The default registry is a function-local static: a registry of factories
// is static configuration, not simulation state. Register at start-up,
// before any concurrent use (registration is not synchronized).
#pragma once

#include <blockwork/framework/system.h>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

using ParameterMap = std::map<std::string, std::vector<double>>;
using StringParameterMap = std::map<std::string, std::string>;

/// The parameters given to a factory, with typed accessors whose errors name
/// the block type, the block and the parameter.
class BlockArguments {
 public:
  BlockArguments(std::string type, std::string name, const ParameterMap& numbers,
                 const StringParameterMap& strings)
      : type_(std::move(type)), name_(std::move(name)), numbers_(numbers), strings_(strings) {}

  const std::string& type() const { return type_; }
  const std::string& name() const { return name_; }
  bool has(const std::string& key) const { return numbers_.count(key) || strings_.count(key); }

  const std::vector<double>& numbers(const std::string& key) const;
  Vector vector(const std::string& key) const;
  /// `key` as a vector of `size` entries: a single number is repeated.
  Vector vector(const std::string& key, int size) const;
  double scalar(const std::string& key) const;
  double scalar(const std::string& key, double default_value) const;
  int integer(const std::string& key) const;
  int integer(const std::string& key, int default_value) const;
  std::vector<int> integers(const std::string& key) const;
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t default_value) const;
  bool flag(const std::string& key, bool default_value) const;  // 0 or 1
  const std::string& string(const std::string& key) const;

  /// Throws "MakeBlock('<type>', '<name>'): parameter '<key>' <what>".
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  std::string type_, name_;
  const ParameterMap& numbers_;
  const StringParameterMap& strings_;
};

using BlockFactory = std::function<std::unique_ptr<System>(const BlockArguments&)>;

struct BlockParameterSpec {
  enum class Kind { kNumbers, kString };
  std::string key;
  Kind kind{Kind::kNumbers};
  bool required{false};
  std::string description;
};

struct BlockType {
  std::string description;
  std::vector<BlockParameterSpec> parameters;
  BlockFactory factory;
  /// The parameters Describe builds the block with to list its ports (port
  /// sizes and counts depend on the parameters, so they are shown for this
  /// example). Empty: the type's defaults, which suffice when every
  /// parameter is optional; a type that needs some gives an example.
  ParameterMap example_numbers{};
  StringParameterMap example_strings{};
};

class BlockRegistry {
 public:
  /// An empty registry.
  BlockRegistry() = default;
  /// A registry holding the primitive blocks of blocks/.
  static BlockRegistry WithPrimitiveBlocks();

  /// Adds a type; throws if `type` is empty, already registered, or has no factory.
  void Register(const std::string& type, BlockType spec);
  bool Has(const std::string& type) const { return types_.count(type) != 0; }
  /// Sorted type names.
  std::vector<std::string> type_names() const;
  /// Unknown types throw, listing the valid ones.
  const BlockType& Get(const std::string& type) const;
  /// The description, the parameters, and the ports of the block built from
  /// the type's example parameters (BlockType::example_numbers), each output
  /// with the inputs it reads directly:
  ///
  ///   gain: y = K u (matrix) or y = k u (scalar)
  ///     k (numbers, optional): scalar gain
  ///     ...
  ///     ports, as built with k = 1:
  ///       input u (size 1)
  ///       output y (size 1) reads u
  ///
  /// ("reads no input" for an output without feedthrough). When the example
  /// cannot be built, the ports line says so and gives the error instead.
  /// Unknown types throw, listing the valid ones.
  std::string Describe(const std::string& type) const;

  std::unique_ptr<System> Make(const std::string& type, const std::string& name,
                               const ParameterMap& numbers,
                               const StringParameterMap& strings = {}) const;

 private:
  std::map<std::string, BlockType> types_;
};

/// The process-wide registry used by MakeBlock / RegisterBlock, created on
/// first use with the primitive blocks.
BlockRegistry& DefaultBlockRegistry();
void RegisterBlock(const std::string& type, BlockType spec);
std::unique_ptr<System> MakeBlock(const std::string& type, const std::string& name,
                                  const ParameterMap& numbers,
                                  const StringParameterMap& strings = {});

}  // namespace blockwork
