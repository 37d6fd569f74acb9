// Runs one benchmark case in a child process, so that its peak memory is its own: the parent
// reads ru_maxrss of the child from wait4 (the kernel's high-water mark of the child's resident
// set, what VmHWM shows in /proc/<pid>/status), and a case that crashes or hangs costs only
// that case.
#pragma once

#include <string>
#include <vector>

namespace bench {

struct ChildResult {
  bool started = false;    // fork and exec succeeded
  bool exited = false;     // exited normally (then exit_code is valid)
  int exit_code = -1;
  int signal = 0;          // the terminating signal, when killed
  bool timed_out = false;  // killed by us after timeout_seconds
  double wall_seconds = 0.0;
  double max_rss_mb = 0.0;  // ru_maxrss of the child (KiB on Linux) / 1024
  double user_seconds = 0.0, system_seconds = 0.0;
  std::string error;  // when !started: why

  bool ok() const { return started && exited && exit_code == 0 && !timed_out; }
};

// Executes argv[0] with argv, stdin from /dev/null and stdout and stderr appended to log_file,
// and waits at most timeout_seconds (then SIGKILL).
ChildResult RunChild(const std::vector<std::string>& argv, const std::string& log_file,
                     double timeout_seconds);

// The last max_bytes of a file (for the reason a child failed), "" when unreadable.
std::string FileTail(const std::string& file, size_t max_bytes = 2000);

// The path of the running executable (/proc/self/exe).
std::string SelfExecutable();

}  // namespace bench
