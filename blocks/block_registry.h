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
// seeds) must be integral values. A matrix parameter (Kind::kMatrix, such
// as a gain's "matrix" or a linear system's A) is one list too: rows, cols,
// then the rows*cols entries row by row ("row-major"), the {rows, cols,
// data} of a diagram file; MatrixParameter(M) writes that list for M.
//
// Primitive types: constant, gain (also as matrix_gain), adder, integrator,
// mux, demux, saturation, range_stop, zero_order_hold, gaussian_noise,
// first_order_lag, product, signal_logger; and the block library of
// blocks/<group>/ (docs/blocks.md lists every type; BlockRegistry::Describe
// lists a type's parameters and ports). Other libraries add theirs with RegisterBlock (or
// BlockRegistry::Register); the robot blocks with RegisterRobotBlockTypes
// (blocks/robot/robot_block_types.h).
//
// Saving goes the other way: BlockRegistry::Save(block) writes the recipe
// (type and parameters) that Make rebuilds the block from, computing the
// same bits, whether the registry or a C++ constructor made it. Each type
// declares the C++ class it makes and a saver (BlockType::SavedAs); every
// type registered here and by RegisterRobotBlockTypes has one (the alias
// matrix_gain saves as gain). What no parameter can express is an error
// naming the block: a TimeFunctionSource other than a clock (its function of
// time), a noise seed beyond 2^53; a class no type makes cannot be saved.
//
// The default registry is a function-local static: a registry of factories
// is static configuration, not simulation state. Register at start-up,
// before any concurrent use (registration is not synchronized).
#pragma once

#include <blockwork/framework/system.h>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <vector>

namespace blockwork {

/// Numeric parameters by name: each a list of doubles (integers as integral values).
using ParameterMap = std::map<std::string, std::vector<double>>;
/// String parameters by name, such as an adder's "signs".
using StringParameterMap = std::map<std::string, std::string>;

/// The parameters given to a factory, with typed accessors whose errors name
/// the block type, the block and the parameter. Every accessor's error is a
/// blockwork::Error thrown through Fail.
class BlockArguments {
 public:
  /// Refers to `numbers` and `strings` (not copied): they must outlive this object.
  BlockArguments(std::string type, std::string name, const ParameterMap& numbers,
                 const StringParameterMap& strings)
      : type_(std::move(type)), name_(std::move(name)), numbers_(numbers), strings_(strings) {}

  /// The block type being made, such as "gain".
  const std::string& type() const { return type_; }
  /// The name the new block gets.
  const std::string& name() const { return name_; }
  /// True if `key` was given, as numbers or as a string.
  bool has(const std::string& key) const { return numbers_.count(key) || strings_.count(key); }

  /// The numbers given for `key`, possibly empty; throws if `key` is missing.
  const std::vector<double>& numbers(const std::string& key) const;
  /// `key` as a vector; throws if it is missing or empty.
  Vector vector(const std::string& key) const;
  /// `key` as a vector of `size` entries: a single number is repeated. Throws
  /// if it is missing, empty, or has neither 1 nor `size` numbers.
  Vector vector(const std::string& key, int size) const;
  /// `key` as `size` entries (a single number repeated), or `default_value`
  /// repeated when `key` is not given; throws as vector(key, size).
  Vector vector_or(const std::string& key, int size, double default_value) const;
  /// A block's vector size: "size" when given (an integer in
  /// 1..limits::kMaxVectorSize, checked before anything of that size is
  /// made), else the largest number count among the given parameters `keys`
  /// (per-entry parameters, a single number standing for every entry), else 1.
  int vector_size(std::initializer_list<const char*> keys) const;
  /// `key`'s one number; throws if it is missing or has another count.
  double scalar(const std::string& key) const;
  /// scalar(key), or `default_value` when `key` is not given.
  double scalar(const std::string& key, double default_value) const;
  /// `key`'s one number as an int; throws unless it is integral and fits an int.
  int integer(const std::string& key) const;
  /// integer(key), or `default_value` when `key` is not given.
  int integer(const std::string& key, int default_value) const;
  /// Every number of `key` as an int; throws if `key` is missing or a number is not integral.
  std::vector<int> integers(const std::string& key) const;
  /// `key`'s one number as an integer in [0, 2^53] (such as a seed), or
  /// `default_value` when not given; throws for another value.
  std::uint64_t unsigned_integer(const std::string& key, std::uint64_t default_value) const;
  /// `key`'s one number, 0 (false) or 1 (true), or `default_value` when not
  /// given; throws for any other value.
  bool flag(const std::string& key, bool default_value) const;
  /// `key` as a matrix, from {rows, cols, then rows*cols entries row by row};
  /// throws if it is missing, the shape is not two integers in
  /// 1..limits::kMaxVectorSize, or the entry count is not rows*cols.
  Matrix matrix(const std::string& key) const;
  /// The string given for `key`; throws if it is missing.
  const std::string& string(const std::string& key) const;

  /// Throws "MakeBlock('<type>', '<name>'): parameter '<key>' <what>".
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  std::string type_, name_;
  const ParameterMap& numbers_;
  const StringParameterMap& strings_;
};

/// The ParameterMap value of a matrix parameter: {rows, cols, M row by row}.
std::vector<double> MatrixParameter(const Matrix& m);
/// The ParameterMap value of a vector parameter: its entries, in order (for savers).
std::vector<double> VectorParameter(const Eigen::Ref<const Vector>& v);

/// Makes a block from checked arguments; may throw blockwork::Error (through
/// BlockArguments' accessors or the block's own constructor).
using BlockFactory = std::function<std::unique_ptr<System>(const BlockArguments&)>;

/// What rebuilds a block: its registered type and the parameters its factory
/// takes. BlockRegistry::Save writes one; Make(recipe.type, name,
/// recipe.numbers, recipe.strings) rebuilds an equal block.
struct BlockRecipe {
  std::string type;             ///< the registered type, such as "gain"
  ParameterMap numbers;         ///< every numeric parameter, explicit (matrices as MatrixParameter)
  StringParameterMap strings;   ///< every string parameter, explicit
};

/// Writes into `recipe` the parameters that rebuild `block` (of the C++ class
/// the type declared in BlockType::block_class) with the type's factory:
/// every parameter that changes the block's behaviour, explicitly, numbers
/// exactly (a saved and rebuilt block computes the same bits). recipe.type
/// comes filled with the registered type's name; a saver whose class several
/// types make (such as a discrete and a continuous form) may set another
/// registered type. Throws blockwork::Error naming the block when it holds
/// something no parameter can express.
using BlockSaver = std::function<void(const System& block, BlockRecipe& recipe)>;

/// One declared parameter of a block type, checked by MakeBlock before the factory runs.
struct BlockParameterSpec {
  /// How the parameter is given.
  enum class Kind {
    kNumbers,  ///< a list of doubles, in the ParameterMap
    kString,   ///< a string, in the StringParameterMap
    kMatrix    ///< a matrix in the ParameterMap: {rows, cols, row-major data} (MatrixParameter)
  };
  std::string key;                ///< the parameter's name, such as "k"
  Kind kind{Kind::kNumbers};      ///< numbers or string; giving the other kind is an error
  bool required{false};           ///< MakeBlock throws when a required parameter is missing
  std::string description;        ///< one line for Describe and for the missing-parameter error

  /// A required list of numbers.
  static BlockParameterSpec Required(std::string key, std::string description);
  /// An optional list of numbers.
  static BlockParameterSpec Optional(std::string key, std::string description);
  /// A required matrix ({rows, cols, row-major data}).
  static BlockParameterSpec RequiredMatrix(std::string key, std::string description);
  /// An optional matrix ({rows, cols, row-major data}).
  static BlockParameterSpec OptionalMatrix(std::string key, std::string description);
  /// A required string.
  static BlockParameterSpec RequiredString(std::string key, std::string description);
  /// An optional string.
  static BlockParameterSpec OptionalString(std::string key, std::string description);
  /// The optional flag "zero_crossings" of a block with switches: "1
  /// (default): witnesses <where>; 0: none".
  static BlockParameterSpec ZeroCrossings(const std::string& where);
};

/// A registered block type: its description, declared parameters and factory.
struct BlockType {
  std::string description;                     ///< one line, such as "y = K u (matrix) or y = k u (scalar)"
  std::vector<BlockParameterSpec> parameters;  ///< every parameter the type accepts
  BlockFactory factory;                        ///< must not be empty (Register throws)
  /// The parameters Describe builds the block with to list its ports (port
  /// sizes and counts depend on the parameters, so they are shown for this
  /// example). Empty: the type's defaults, which suffice when every
  /// parameter is optional; a type that needs some gives an example.
  ParameterMap example_numbers{};
  StringParameterMap example_strings{};  ///< string parameters of that example
  /// The C++ class the factory makes (typeid of the block), for saving:
  /// with `save`, or neither. Several types may name one class (an alias
  /// such as matrix_gain): the first registered with a saver saves it.
  const std::type_info* block_class{nullptr};
  BlockSaver save{};  ///< writes a block's recipe; empty: blocks of this type cannot be saved

  /// Sets block_class to Block and `save` to `write`, which gets the block as
  /// a `const Block&`: `type = SavedAs<Gain>(type, [](const Gain& g, BlockRecipe& r) {...})`.
  template <class Block, class Write>
  static BlockType SavedAs(BlockType type, Write write) {
    type.block_class = &typeid(Block);
    type.save = [write](const System& block, BlockRecipe& recipe) {
      write(static_cast<const Block&>(block), recipe);
    };
    return type;
  }
};

/// Block types by name: the factories MakeBlock uses.
class BlockRegistry {
 public:
  /// An empty registry.
  BlockRegistry() = default;
  /// A registry holding the primitive blocks of blocks/ and the block library
  /// of its group folders (blocks/block_library.h).
  static BlockRegistry WithPrimitiveBlocks();

  /// Adds a type; throws if `type` is empty, already registered, or has no factory.
  void Register(const std::string& type, BlockType spec);
  /// True if `type` is registered.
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

  /// The recipe that rebuilds `block`: the type registered with a saver for
  /// its C++ class, and the parameters that saver writes. Throws
  /// blockwork::Error naming the block (its path) and its C++ class when no
  /// registered type can save it ("block 'ctrl/f' (class ...) cannot be
  /// saved: no registered block type saves this class").
  BlockRecipe Save(const System& block) const;
  /// True when Save(block) has a saver to call (it may still throw).
  bool CanSave(const System& block) const;

  /// Builds a block of `type` called `name`. Throws blockwork::Error for an
  /// unknown type (listing the valid ones), an unknown parameter or one of
  /// the wrong kind (listing the valid ones), a missing required parameter,
  /// or whatever the factory throws.
  std::unique_ptr<System> Make(const std::string& type, const std::string& name,
                               const ParameterMap& numbers,
                               const StringParameterMap& strings = {}) const;

 private:
  std::map<std::string, BlockType> types_;
  std::map<std::type_index, std::string> saver_of_class_;  // class -> first type registered with a saver
};

/// The process-wide registry used by MakeBlock / RegisterBlock, created on
/// first use with the primitive blocks.
BlockRegistry& DefaultBlockRegistry();
/// DefaultBlockRegistry().Register: same checks and errors.
void RegisterBlock(const std::string& type, BlockType spec);
/// DefaultBlockRegistry().Make: same checks and errors.
std::unique_ptr<System> MakeBlock(const std::string& type, const std::string& name,
                                  const ParameterMap& numbers,
                                  const StringParameterMap& strings = {});

}  // namespace blockwork
