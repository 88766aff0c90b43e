// Runs a program for a test and captures what it printed: the command-line tests call the real
// `rig` executable, exactly as a user would.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rig::testing {

struct ProcessResult {
  int status = -1;  // exit status, or 128 + signal
  std::string out;
  std::string err;
};

ProcessResult run_process(const std::vector<std::string>& argv,
                          const std::vector<std::string>& extra_env = {});

// A program running beside the test (stdout and stderr to files in `dir`); killed with
// SIGKILL and reaped if still running when the object goes away.
class ChildProcess {
 public:
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& dir);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  void kill(int signal);
  int wait();  // exit status, or 128 + signal
  bool running();
  int pid() const { return pid_; }
  // After wait(): whether a signal ended it (its status 128 + that signal) rather than exit().
  bool signaled() const { return signaled_; }

 private:
  int pid_ = -1;
  bool reaped_ = false;
  int status_ = -1;
  bool signaled_ = false;
};

// A fresh directory under the system temp dir, removed when the object goes away.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);

}  // namespace rig::testing
