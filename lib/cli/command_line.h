// Command-line handling shared by every binary: abseil flags, plus a --help
// that lists the program's own flags (abseil's lists only flags defined in a
// file named after the program, and exits 1).
#ifndef UAVTRACK_CLI_COMMAND_LINE_H_
#define UAVTRACK_CLI_COMMAND_LINE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace uavtrack::cli {

// The help text: `usage`, then every flag not defined inside abseil itself,
// sorted, with its default and description.
std::string HelpText(absl::string_view usage);

// Parses argv. With --help, -h or -help anywhere: prints HelpText(usage) to
// stdout and exits 0. An unknown flag or a bad value: abseil prints the error
// and exits 1. Stray positional arguments: an error, exit 1. Returns normally
// only when every flag parsed.
void ParseCommandLine(int argc, char** argv, absl::string_view usage);

// The same for a program that takes arguments besides flags: returns them
// (everything that is not a flag, and everything after "--").
std::vector<std::string> ParseCommandLineWithArguments(int argc, char** argv, absl::string_view usage);

// Prints "error: <message>" to stderr and returns 1, the exit status of
// every tool on a usage or input error.
int ReportError(const absl::Status& status);

}  // namespace uavtrack::cli

#endif  // UAVTRACK_CLI_COMMAND_LINE_H_
