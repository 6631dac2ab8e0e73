// Run directories: one run's files in one folder, made whole or recognisably
// not (docs/hardening.md, "Run directories"). Shared by every program that
// writes runs (examples/paper_reproduction, `blockwork run`):
//
//   const std::string id = NewRunId();
//   CreateFolders(dir);
//   ClearRunDirectory(dir, layout);     // the previous run's marker first, then its files
//   ... write each file atomically (atomic_file.h), collecting their names ...
//   WriteRunMarker(dir, id, "program", written);   // last
//   CheckRunDirectory(dir, layout);     // "" when the folder holds one whole run
//
// A RunDirectoryLayout says what a program's runs write, so that clearing
// removes exactly those names (a user's own files stay) and checking
// refuses one of them that the marker does not list.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace blockwork {

/// A run's id: "<UTC time>-<pid>-<8 hex digits>", e.g.
/// "20261222T031900Z-12345-9f3a1c07".
std::string NewRunId();

/// The completion marker of a run directory, written last.
constexpr const char* kRunMarker = "run.json";

/// The SHA-256 of `bytes` as 64 lowercase hex digits.
std::string Sha256Hex(const std::string& bytes);

/// What a program's runs write into a run directory.
struct RunDirectoryLayout {
  /// Sub-folders (relative paths) a run may write besides the run
  /// directory itself (paper_reproduction: one per variant); an emptied one
  /// is removed by ClearRunDirectory.
  std::vector<std::string> folders;
  /// The names of the files a run writes, in the run directory and in each
  /// of `folders`.
  std::vector<std::string> files;
  /// Whether a file called `name` in `figures/` (of the run directory or of
  /// one of `folders`) is a run's figure; empty: no file there is.
  std::function<bool(const std::string& name)> is_figure;
  /// Fixed names of temporaries (files or folders) left by older versions
  /// of the program; removed and refused like any other temporary.
  std::vector<std::string> old_temporaries;
};

/// Prepares `dir` for a new run: removes the previous run's marker first
/// (so from then on the folder is not a complete run), then every file the
/// marker listed and every file `layout` names (figures included), and the
/// temporaries of processes that are gone (".<name>.tmp.<pid>.<random>";
/// a live process's are its own); then removes `figures/` and the folders of
/// `layout.folders` if that emptied them. Other files are left alone.
/// Throws blockwork::Error naming a file that cannot be removed.
void ClearRunDirectory(const std::string& dir, const RunDirectoryLayout& layout);

/// Writes `dir`/run.json, atomically: `run_id`, `program`, `status` (when
/// not empty), the UTC time, and each of `files` (plain paths relative to
/// `dir`) with its size and SHA-256 as read back from disk. Throws
/// blockwork::Error when a path is not plain or a file cannot be read.
void WriteRunMarker(const std::string& dir, const std::string& run_id, const std::string& program,
                    const std::vector<std::string>& files, const std::string& status = "");

/// "" when `dir` holds one whole run: a marker naming a run id, every file
/// it lists as listed (size, SHA-256), every listed metrics.json naming the
/// same id, and no file of `layout` (nor a temporary) that it does not list.
/// Otherwise what is wrong, e.g. "no completion marker 'run.json' ...".
std::string CheckRunDirectory(const std::string& dir, const RunDirectoryLayout& layout);

/// Creates the folder `path` and its missing parents (like mkdir -p).
/// Throws blockwork::Error naming the folder that could not be made and the
/// system's reason.
void CreateFolders(const std::string& path);

/// `text` as a JSON string literal, quotes included: the quote, the
/// backslash and control characters escaped (`\n`, `\t`, `\u00XX`); other
/// bytes as they are (UTF-8 passes through).
std::string JsonString(const std::string& text);

}  // namespace blockwork
