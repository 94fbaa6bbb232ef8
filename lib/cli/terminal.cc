#include "lib/cli/terminal.h"

#include <sys/ioctl.h>
#include <unistd.h>

namespace uavtrack::cli {

int TerminalColumns(int fd) {
  if (!isatty(fd)) return 0;
  winsize size{};
  if (ioctl(fd, TIOCGWINSZ, &size) != 0) return 0;
  return size.ws_col;
}

}  // namespace uavtrack::cli
