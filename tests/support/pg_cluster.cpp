#include "pg_cluster.h"

#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace rig::testing {

namespace {

namespace fs = std::filesystem;

// Debian keeps the server's programs in /usr/lib/postgresql/VERSION/bin: the newest there.
std::string server_bin() {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/usr/lib/postgresql", ec)) {
    if (fs::exists(entry.path() / "bin" / "initdb")) found.push_back(entry.path() / "bin");
  }
  if (found.empty())
    throw std::runtime_error(
        "no PostgreSQL server here (/usr/lib/postgresql/*/bin/initdb): install Debian's "
        "postgresql (scripts/test does)");
  std::sort(found.begin(), found.end());
  return found.back().string();
}

const passwd* server_user() {
  if (geteuid() != 0) return nullptr;
  if (const passwd* p = getpwnam("postgres")) return p;
  return getpwnam("nobody");
}

}  // namespace

std::vector<std::string> PgCluster::as_server_user(std::vector<std::string> argv) const {
  const passwd* user = server_user();
  if (!user) return argv;
  argv.insert(argv.begin(), {"/usr/sbin/runuser", "-u", user->pw_name, "--"});
  return argv;
}

PgCluster::PgCluster() : bin_(server_bin()) {
  if (const passwd* user = server_user()) {
    if (::chown(dir_.path().c_str(), user->pw_uid, user->pw_gid) != 0)
      throw std::runtime_error("cannot give " + dir_.path().string() + " to " + user->pw_name);
  }
  const std::string data = (dir_ / "data").string();
  const ProcessResult init = run_process(as_server_user(
      {bin_ + "/initdb", "-D", data, "-A", "trust", "-U", "rig", "-E", "UTF8", "--no-sync"}));
  if (init.status != 0) throw std::runtime_error("initdb failed: " + init.out + init.err);
  // No TCP at all: the socket in our folder; fsync off, as the data is thrown away.
  const ProcessResult start = run_process(as_server_user(
      {bin_ + "/pg_ctl", "-D", data, "-l", (dir_ / "server.log").string(), "-w", "-t", "60", "-o",
       "-c listen_addresses='' -k " + dir_.path().string() + " -c fsync=off -c max_connections=40" +
           (std::getenv("RIG_TEST_PG_LOG_ALL") ? " -c log_statement=all" : ""),
       "start"}));
  if (start.status != 0)
    throw std::runtime_error("pg_ctl start failed: " + start.out + start.err +
                             read_text(dir_ / "server.log"));
  started_ = true;
}

PgCluster::~PgCluster() {
  if (!started_) return;
  if (const char* keep = std::getenv("RIG_TEST_PG_LOG_ALL"))  // for a debugger: the server's log
    fs::copy_file(dir_ / "server.log", keep, fs::copy_options::overwrite_existing);
  run_process(as_server_user(
      {bin_ + "/pg_ctl", "-D", (dir_ / "data").string(), "-m", "immediate", "-w", "stop"}));
}

std::string PgCluster::url(const std::string& database) const {
  return "postgresql://rig@/" + database + "?host=" + dir_.path().string();
}

std::string PgCluster::create_database(const std::string& name) const {
  query("postgres", "CREATE DATABASE " + name);
  return url(name);
}

std::string PgCluster::query(const std::string& database, const std::string& sql) const {
  const ProcessResult r = run_process(
      {"/usr/bin/psql", url(database), "-X", "-q", "-A", "-t", "-v", "ON_ERROR_STOP=1", "-c", sql});
  if (r.status != 0) throw std::runtime_error("psql: " + sql + ": " + r.err);
  std::string out = r.out;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

}  // namespace rig::testing
