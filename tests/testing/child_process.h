// A program run as a child process whose stdout is read line by line while
// it runs, and which can be sent signals: for tests of a server binary.
#ifndef UAVTRACK_TESTS_TESTING_CHILD_PROCESS_H_
#define UAVTRACK_TESTS_TESTING_CHILD_PROCESS_H_

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace uavtrack::testing_util {

class ChildProcess {
 public:
  // Starts argv[0] with the arguments; stderr goes to a file read by
  // Stderr(). Check running().
  explicit ChildProcess(const std::vector<std::string>& argv);
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess();  // kills it if still running

  bool running() const { return pid_ > 0; }
  // The next line of stdout without its newline; nothing at end of file or
  // after 30 s without output.
  std::optional<std::string> ReadLine();
  void Signal(int signal);
  // Waits for the exit: its exit code, or -1 when it did not exit normally.
  int Wait();
  // Everything written to stderr so far.
  std::string Stderr() const;

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string pending_;  // stdout read but not yet returned
  std::string stderr_path_;
};

}  // namespace uavtrack::testing_util

#endif  // UAVTRACK_TESTS_TESTING_CHILD_PROCESS_H_
