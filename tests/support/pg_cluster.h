// A throwaway PostgreSQL cluster for a test (issue 16): initdb in a temporary folder, the
// server started with pg_ctl on a Unix socket in that folder (no TCP port to collide on), and
// stopped and removed when the object goes away. initdb refuses root: as root, the server's
// programs run as the unprivileged `postgres` (or `nobody`) user, as a lab's service would.
#pragma once

#include <string>

#include "process.h"

namespace rig::testing {

class PgCluster {
 public:
  PgCluster();  // throws std::runtime_error with initdb's or the server's log when it fails
  ~PgCluster();
  PgCluster(const PgCluster&) = delete;
  PgCluster& operator=(const PgCluster&) = delete;

  // libpq's URL of a database of this cluster, as `rig --db` takes it.
  std::string url(const std::string& database = "postgres") const;
  // A new, empty database; returns its URL.
  std::string create_database(const std::string& name) const;
  // One SQL statement through psql; its rows as `a|b` lines.
  std::string query(const std::string& database, const std::string& sql) const;

 private:
  std::vector<std::string> as_server_user(std::vector<std::string> argv) const;

  TempDir dir_;
  std::string bin_;
  bool started_ = false;
};

}  // namespace rig::testing
