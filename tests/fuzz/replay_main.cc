// main() of the fuzz target in the normal builds: runs LLVMFuzzerTestOneInput
// on every file of the folders (or files) named on the command line, in
// name order, so the corpus and every input a fuzz run found are replayed
// by the Release and ASan+UBSan suites without libFuzzer. A seed named
// valid_*.yaml must also load and build without error, so the seeds keep
// reaching past the checks as the format evolves (a seed that is refused
// fuzzes only the error paths). Exits non-zero on any failure.
#include <blockwork/io/diagram_file.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p)) {
        if (e.is_regular_file()) inputs.push_back(e.path());
      }
    } else {
      inputs.push_back(p);
    }
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::cerr << "replay: no inputs\n";
    return 1;
  }
  int valid = 0;
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    if (!in) {
      std::cerr << "replay: cannot read " << p << "\n";
      return 1;
    }
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    if (p.filename().string().rfind("valid_", 0) == 0) {
      try {
        blockwork::io::BuildDiagram(blockwork::io::ParseDiagramFile(bytes, p.filename().string()));
        ++valid;
      } catch (const blockwork::Error& e) {
        std::cerr << "replay: seed " << p << " must load and build: " << e.what() << "\n";
        return 1;
      }
    }
  }
  std::cout << "replay: " << inputs.size() << " inputs, each parsed and built or refused with blockwork::Error; "
            << valid << " valid seeds built\n";
  return 0;
}
