#include "lib/cli/terminal.h"

#include <sys/ioctl.h>
#include <unistd.h>

namespace uavtrack::cli {
namespace {

winsize SizeOf(int fd) {
  winsize size{};
  if (!isatty(fd) || ioctl(fd, TIOCGWINSZ, &size) != 0) return winsize{};
  return size;
}

}  // namespace

int TerminalColumns(int fd) { return SizeOf(fd).ws_col; }

int TerminalRows(int fd) { return SizeOf(fd).ws_row; }

}  // namespace uavtrack::cli
