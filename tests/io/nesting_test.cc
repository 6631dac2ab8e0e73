// The loader and the builder run on the caller's stack up to
// internal::kInPlaceNesting levels of files or diagrams, and on the deep
// stack past it (io/deep_stack.h): both ways give the same diagram. A
// loader that finds itself too deep starts again on the deep stack.
#include <blockwork/io/deep_stack.h>
#include <blockwork/io/diagram_file.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace blockwork::io {
namespace {

namespace fs = std::filesystem;
constexpr int kBudget = internal::kInPlaceNesting;

// `levels` inline diagrams one inside the other ("d1/d2/.../c"), the last holding a constant.
std::string InlineNest(int levels) {
  std::string open, close;
  for (int k = 1; k <= levels; ++k) {
    open += "{name: d" + std::to_string(k) + ", diagram: {blocks: [";
    close += "]}}";
  }
  return "name: top\nblocks: [" + open + "{name: c, type: constant, parameters: {value: 2}}" + close + "]\n";
}

// The path of the constant under `levels` nested diagrams: "d1/d2/.../c".
std::string LeafPath(int levels) {
  std::string path;
  for (int k = 1; k <= levels; ++k) path += "d" + std::to_string(k) + "/";
  return path + "c";
}

TEST(Nesting, InlineDiagramsPastTheInPlaceBudgetLoadAndBuildTheSame) {
  for (int levels : {kBudget - 1, kBudget, kBudget + 1, 3 * kBudget}) {
    const DiagramFile file = ParseDiagramFile(InlineNest(levels), "nest.yaml");
    const BuiltDiagram built = BuildDiagram(file);
    ASSERT_EQ(built.diagram->leaves().size(), 1u) << levels;
    EXPECT_EQ(built.diagram->leaves()[0]->path_name(), "top/" + LeafPath(levels)) << levels;
    auto ctx = built.diagram->CreateDefaultContext();
    EXPECT_EQ(built.diagram->GetSystemByPath(LeafPath(levels)).get_output_port(OutputPortIndex(0))
                  .Eval(ctx->GetSubsystemContext(built.diagram->GetSystemByPath(LeafPath(levels))))(0),
              2.0)
        << levels;
  }
}

TEST(Nesting, IncludeChainsPastTheInPlaceBudgetLoadTheSame) {
  const fs::path dir = fs::temp_directory_path() / ("blockwork_nesting_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const int files = 3 * kBudget;
  for (int k = 1; k < files; ++k) {
    std::ofstream(dir / ("f" + std::to_string(k) + ".yaml"))
        << "name: d\nblocks:\n  - {name: d" << k << ", include: f" << k + 1 << ".yaml}\n";
  }
  std::ofstream(dir / ("f" + std::to_string(files) + ".yaml"))
      << "name: d\nblocks:\n  - {name: c, type: constant, parameters: {value: 2}}\n";
  for (int first : {files - kBudget + 2, files - kBudget + 1, files - kBudget, 1}) {
    const int chain = files - first + 1;  // files read; the root is level 1, so chain - 1 nested diagrams
    const DiagramFile file = LoadDiagramFile((dir / ("f" + std::to_string(first) + ".yaml")).string());
    EXPECT_EQ(file.files_read.size(), static_cast<std::size_t>(chain));
    const BuiltDiagram built = BuildDiagram(file);
    ASSERT_EQ(built.diagram->leaves().size(), 1u);
    std::string path;
    for (int k = first; k < files; ++k) path += "d" + std::to_string(k) + "/";
    EXPECT_EQ(built.diagram->leaves()[0]->path_name(), "d/" + path + "c") << chain;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace blockwork::io
