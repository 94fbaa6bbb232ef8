#include "lib/cli/command_line.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::cli {

std::string HelpText(absl::string_view usage) {
  std::vector<const absl::CommandLineFlag*> flags;
  for (const auto& [name, flag] : absl::GetAllFlags()) {
    if (absl::StrContains(flag->Filename(), "absl/")) continue;
    flags.push_back(flag);
  }
  std::sort(flags.begin(), flags.end(),
            [](const auto* a, const auto* b) { return a->Name() < b->Name(); });
  std::string out = absl::StrCat(usage, "\n\nFlags:\n");
  for (const absl::CommandLineFlag* flag : flags) {
    absl::StrAppend(&out, "  --", flag->Name(), " (default: \"", flag->DefaultValue(), "\")\n      ",
                    flag->Help(), "\n");
  }
  absl::StrAppend(&out, "  --help, -h\n      Print this text and exit.\n");
  return out;
}

std::vector<std::string> ParseCommandLineWithArguments(int argc, char** argv, absl::string_view usage) {
  for (int i = 1; i < argc; ++i) {
    const absl::string_view arg = argv[i];
    if (arg == "--") break;
    if (arg == "--help" || arg == "-h" || arg == "-help") {
      std::fputs(HelpText(usage).c_str(), stdout);
      std::exit(0);
    }
  }
  absl::SetProgramUsageMessage(usage);
  const std::vector<char*> rest = absl::ParseCommandLine(argc, argv);
  return std::vector<std::string>(rest.begin() + 1, rest.end());
}

void ParseCommandLine(int argc, char** argv, absl::string_view usage) {
  const std::vector<std::string> rest = ParseCommandLineWithArguments(argc, argv, usage);
  if (!rest.empty()) {
    std::fprintf(stderr, "error: unexpected argument '%s' (see --help)\n", rest[0].c_str());
    std::exit(1);
  }
}

int ReportError(const absl::Status& status) {
  std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
  return 1;
}

}  // namespace uavtrack::cli
