// Reading YAML trees (yaml_tree.h) into descriptions: the checked accessors
// every file format of blockwork uses (diagram files, study files), so that
// each says "file:line:column: <what> must be ..." the same way. Internal to
// io/ and the folders above it; not a general YAML API.
#pragma once

#include <blockwork/io/diagram_file.h>
#include <blockwork/io/path.h>
#include <blockwork/io/yaml_tree.h>

#include <string>
#include <vector>

namespace blockwork::io {

/// " (did you mean 'gain', 'gains'?)" for up to three of `valid` within a
/// few edits of `wrong` (or starting with it), or "".
std::string Closest(const std::string& wrong, const std::vector<std::string>& valid);

/// `n`, when it is of `kind`; else throws "<where>: <what> must be a map, not ...".
const YamlNode& Expect(const YamlNode& n, YamlNode::Kind kind, const std::string& what);
/// Throws at the first key of `map` not in `allowed`, naming the closest valid ones.
void CheckKeys(const YamlNode& map, const std::vector<std::string>& allowed, const std::string& what);
/// A scalar's text.
std::string Text(const YamlNode& n, const std::string& what);
/// An unquoted scalar as a number (io::ParseNumber: inf and nan included).
double Number(const YamlNode& n, const std::string& what);
/// Number, finite.
double FiniteNumber(const YamlNode& n, const std::string& what);
/// Number, an integer in lo..hi.
long Integer(const YamlNode& n, const std::string& what, long lo, long hi);
/// true/false (or 1/0).
bool Flag(const YamlNode& n, const std::string& what);
/// A number or a list of numbers (at most limits::kMaxVectorSize).
std::vector<double> Numbers(const YamlNode& n, const std::string& what);
/// {rows, cols, data} as the registry takes a matrix: {rows, cols, row-major data}.
std::vector<double> MatrixNumbers(const YamlNode& n, const std::string& what);
/// A name checked by the framework's name rule (CheckName), `kind` naming it ("block", "metric").
std::string ReadName(const YamlNode& n, const std::string& kind);
/// ParsePath, its errors at `where`.
Path ParseAt(const std::string& text, const SourcePosition& where);

/// The bytes of the file `path` (at most kMaxYamlBytes), `role` naming it in
/// messages ("diagram file", "study file"); errors at `named_at`.
std::string ReadFile(const std::string& path, const SourcePosition& named_at, const std::string& role);
/// `relative` resolved against the folder of `including_file` (the current
/// folder for "<text>"), lexically normalized; an absolute path as it is.
std::string Resolve(const std::string& relative, const std::string& including_file);

/// Reads a `metrics:` list into `metrics` (docs/diagram-files.md,
/// "Metrics"); a metric named like one already there replaces it.
void ReadMetrics(const YamlNode& n, std::vector<MetricDescription>& metrics);
/// Throws at the first metric that reads a port `log` does not log.
void CheckMetricsAreLogged(const std::vector<MetricDescription>& metrics, const LogDescription& log);

}  // namespace blockwork::io
