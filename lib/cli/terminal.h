// The size of the terminal a program writes to, so that text meant for a
// person can be wrapped or cut to fit it. Read it again before each
// drawing: a user may resize the window at any time (SIGWINCH).
#ifndef UAVTRACK_CLI_TERMINAL_H_
#define UAVTRACK_CLI_TERMINAL_H_

namespace uavtrack::cli {

// The columns of the terminal on file descriptor `fd`; 0 when `fd` is no
// terminal (a pipe, a file) or its size is unknown.
int TerminalColumns(int fd);

// Its rows likewise; 0 when unknown.
int TerminalRows(int fd);

}  // namespace uavtrack::cli

#endif  // UAVTRACK_CLI_TERMINAL_H_
