// A main for builds without libFuzzer (gcc, the normal test suite): runs
// LLVMFuzzerTestOneInput once over every file in the directories (or the
// files) named on the command line, so the seed corpus and every crash ever
// found replay as a plain test. A crash, abort or sanitizer report fails the
// test like any other; a named directory that does not exist fails it too,
// since a test replaying nothing would pass for the wrong reason.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

namespace fs = std::filesystem;

bool ReadFile(const fs::path& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg(argv[i]);
    std::error_code error;
    if (fs::is_regular_file(arg, error)) {
      inputs.push_back(arg);
      continue;
    }
    if (!fs::is_directory(arg, error)) {
      std::fprintf(stderr, "error: %s: no such file or directory\n", argv[i]);
      return 2;
    }
    for (const fs::directory_entry& entry : fs::directory_iterator(arg, error)) {
      // Dot files (.gitkeep) hold directories in git, they are not inputs.
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') {
        inputs.push_back(entry.path());
      }
    }
    if (error) {
      std::fprintf(stderr, "error: %s: %s\n", argv[i], error.message().c_str());
      return 2;
    }
  }
  // Sorted, so that a failure reproduces in the same order.
  std::sort(inputs.begin(), inputs.end());
  for (const fs::path& path : inputs) {
    std::string bytes;
    if (!ReadFile(path, &bytes)) {
      std::fprintf(stderr, "error: %s: cannot read\n", path.c_str());
      return 2;
    }
    std::fprintf(stderr, "replaying %s (%zu bytes)\n", path.c_str(), bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::fprintf(stderr, "replayed %zu inputs\n", inputs.size());
  return 0;
}
