// What the rig serve tests share: a database made by the real import and fit code, a server
// (rig::web::Server) on a free port of 127.0.0.1 in a thread of the test, stopped by handle,
// and cpp-httplib's client to talk to it.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>
#ifdef _res  // <resolv.h>, through httplib.h; Eigen names parameters _res
#undef _res
#endif

#include <memory>
#include <string>
#include <thread>

#include "process.h"
#include "rig/app/fit/fit_request.h"
#include "rig/app/common/store_access.h"
#include "rig/db/csv_import.h"
#include "rig/web/server.h"

namespace rig::web::testing {

inline const std::string kData = RIG_TEST_DATA_DIR;

// Imports the paper's Table 1 (with `sensor` and `notes`) and fits it once: one session with
// 16 steps and one stored fit. Returns the session id.
inline int64_t import_and_fit(db::Store& store, const std::string& sensor,
                              const std::string& notes = {}) {
  const std::string file = kData + "/paper-table1.csv";
  db::ImportOptions options;
  options.sensor = sensor;
  if (!notes.empty()) options.notes = notes;
  const int64_t id =
      db::import_readings(store, file, db::parse_reading_csv(file), options).session_id;
  app::fit_and_store(store, id, app::fit_request({}, store.session(id)));
  return id;
}

// A server over `options` (port 0 unless given), serving in its own thread until destroyed.
class RunningServer {
 public:
  explicit RunningServer(ServeOptions options)
      : server_(std::make_unique<Server>(std::move(options))),
        thread_([this] { server_->run(); }) {}
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  RunningServer(const RunningServer&) = delete;
  RunningServer& operator=(const RunningServer&) = delete;

  int port() const { return server_->port(); }
  Server& server() { return *server_; }
  // A client with timeouts, so that a server that does not answer fails the test.
  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port());
    c->set_connection_timeout(5);
    c->set_read_timeout(20);
    c->set_write_timeout(5);
    return c;
  }
  std::string origin() const { return "http://127.0.0.1:" + std::to_string(port()); }

 private:
  std::unique_ptr<Server> server_;
  std::thread thread_;
};

// A temporary database with the paper's session imported and fitted, and a server over it.
class ServedDatabase : public ::testing::Test {
 protected:
  ServeOptions options(bool allow_edit = false) const {
    ServeOptions o;
    o.db_path = db_path();
    o.allow_edit = allow_edit;
    o.software_version = "test";
    return o;
  }
  std::filesystem::path db_path() const { return dir_ / "rig.db"; }
  db::Store store(app::StoreAccess access = app::StoreAccess::kCreate) const {
    return app::open_store(db_path(), access);
  }

  rig::testing::TempDir dir_;
};

inline int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace rig::web::testing
