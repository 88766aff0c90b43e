// `rig serve` as a process beside the test, as a lab runs it: started on port 0 over a
// database, ready once it printed its `listening` line, stopped by pid.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "web_test_util.h"

namespace rig::web::testing {

class ServeChild {
 public:
  // Starts rig serve over `db` with `extra`, its output in `dir`; port() is 0 when no ready
  // line came in 20 s (a failure is added).
  ServeChild(const std::filesystem::path& db, const std::filesystem::path& dir,
             const std::vector<std::string>& extra)
      : dir_(dir) {
    std::vector<std::string> args{RIG_BINARY, "serve", "--port", "0", "--db", db.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::filesystem::create_directories(dir_);
    child_ = std::make_unique<rig::testing::ChildProcess>(args, dir_);
    const std::regex ready(R"(listening http://([0-9.]+):(\d+)\n)");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline && child_->running()) {
      std::smatch m;
      const std::string out = rig::testing::read_text(dir_ / "child.stdout");
      if (std::regex_search(out, m, ready)) {
        host_ = m[1];
        port_ = std::stoi(m[2]);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // waiting, not asserting
    }
    ADD_FAILURE() << "no ready line: " << err();
  }

  int port() const { return port_; }
  const std::string& host() const { return host_; }
  rig::testing::ChildProcess& process() { return *child_; }
  std::string err() const { return rig::testing::read_text(dir_ / "child.stderr"); }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<rig::testing::ChildProcess> child_;
  std::string host_;
  int port_ = 0;
};

}  // namespace rig::web::testing
