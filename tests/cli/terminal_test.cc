#include "lib/cli/terminal.h"

#include <pty.h>
#include <unistd.h>

#include "gtest/gtest.h"

namespace uavtrack::cli {
namespace {

TEST(TerminalColumnsTest, ATerminalsWidthAndNoneForAPipe) {
  int master = -1;
  int slave = -1;
  winsize size{};
  size.ws_row = 24;
  size.ws_col = 60;
  ASSERT_EQ(openpty(&master, &slave, nullptr, nullptr, &size), 0);
  EXPECT_EQ(TerminalColumns(slave), 60);
  EXPECT_EQ(TerminalRows(slave), 24);
  close(master);
  close(slave);
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  EXPECT_EQ(TerminalColumns(pipe_fds[1]), 0);
  EXPECT_EQ(TerminalRows(pipe_fds[1]), 0);
  close(pipe_fds[0]);
  close(pipe_fds[1]);
}

}  // namespace
}  // namespace uavtrack::cli
