// Numbers in diagram files: exact both ways. Out, the shortest text that
// reads back as the same double (std::to_chars); in, std::from_chars, with
// YAML's infinities (inf, .inf, -.inf, .Inf, ...) and without NaN.
#pragma once

#include <string>

namespace blockwork::io {

/// The shortest text that reads back as `x` ("0.1", "1e-07", "inf", "-inf").
std::string FormatNumber(double x);

/// Parses the whole of `text` as a double: decimal or scientific notation,
/// an optional sign, or an infinity (inf, .inf, infinity in any case, with a
/// sign). Throws blockwork::Error "<what>: ..." for NaN (in any spelling),
/// text that is not a number, trailing characters, or a value out of the
/// double range (too large, or so small that it would round to 0).
double ParseNumber(const std::string& text, const std::string& what);

}  // namespace blockwork::io
