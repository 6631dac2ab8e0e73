// Writing YAML text for diagram files: scalars quoted only when needed,
// numbers exact, a block's parameters in its type's declared order.
// Internal to io/ (the writer and the variant differ share it).
#pragma once

#include <blockwork/io/diagram_file.h>

#include <string>
#include <vector>

namespace blockwork::io::yaml_text {

/// `s` as a YAML scalar: plain when it reads back as the same text, else double-quoted.
std::string Scalar(const std::string& s);
/// An exact number (".inf" / "-.inf" for the infinities).
std::string Number(double x);
/// One number, or a flow list "[a, b, c]".
std::string Numbers(const std::vector<double>& v);
/// A matrix parameter ({rows, cols, data...} as the registry holds it) as "{rows: R, cols: C, data: [...]}".
std::string MatrixText(const std::vector<double>& v);
/// The value of parameter `key` of `block` as YAML text (numbers, matrix or string by its declared kind).
std::string ParameterText(const BlockDescription& block, const BlockParameterSpec& spec);
/// "<indent>parameters:\n<indent>  key: value\n..." in the type's declared
/// order ("" when the block gives none). Throws naming the block when it
/// holds a parameter its type does not declare (a saver's mistake).
std::string Parameters(const BlockDescription& block, const std::string& indent, const BlockRegistry& registry);

}  // namespace blockwork::io::yaml_text
