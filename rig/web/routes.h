// What the route files of rig/web share (private to rig/web): the server's settings, how a
// request opens the store, the parsing of query values, and the one place where an exception
// becomes an HTTP status.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stop_token>
#include <string>

#include "heavy.h"
#include "http.h"
#include "rig/app/common/store_access.h"
#include "rig/app/review/session_admin.h"
#include "rig/db/store.h"
#include "rig/web/server.h"

namespace rig::web {

struct Context {
  ServeOptions options;
  std::string csrf_token;                // random per server process; every form carries it
  std::shared_ptr<HeavyRequests> heavy;  // the heavy requests in flight (heavy.h)

  // A connection of its own per request: SQLite connections are not shared between the
  // server's threads, and a reader in WAL mode sees every step a run has committed.
  db::Store open(app::StoreAccess access) const { return app::open_store(options.db_path, access); }
};

// The HTTP status for the exception in flight, and its message: db::NotFound 404; a bad value
// (std::invalid_argument, solver::DataError, db::InputError) 400; db::LeaseHeld and
// db::AcceptConflict 409; app::Cancelled 503 (the client went away or the server stops: no
// fault); anything else 500.
struct Failure {
  int status = 500;
  std::string message;
};
Failure current_failure() noexcept;

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);
// An answer given before routing or instead of a route (421, 405, 400, 413, 503, 404):
// {"error": message, "status": N} under /api/, as every API answer; elsewhere a short page
// (not the pages' frame, so that refusing a client costs little).
void send_error(const httplib::Request& req, httplib::Response& res, int status,
                const std::string& message);
// A JSON route: the handler's object, or {"error": ..., "status": N} with the status of
// current_failure().
httplib::Server::Handler json_route(
    const Context& context,
    std::function<nlohmann::json(const Context&, const httplib::Request&)> fn);

// A route that reads per-reading data (heavy.h): `fn` runs under the cap with its request's
// stop token (for rig::app's long calls), else the answer is 503 with Retry-After; a request
// stopped (app::Cancelled) is answered 503 by current_failure(), without more work.
using HeavyHandler =
    std::function<void(const httplib::Request&, httplib::Response&, std::stop_token)>;
httplib::Server::Handler heavy_route(const Context& context, HeavyHandler fn);
// A place under the cap for a heavy answer that outlives its handler (a chunked stream keeps
// it in its provider); nullptr, with the 503 sent, when there is none.
std::shared_ptr<HeavyRequests::Slot> enter_heavy(const Context& context,
                                                 const httplib::Request& req,
                                                 httplib::Response& res);
// json_route and page_route (page.h) as heavy routes.
httplib::Server::Handler heavy_json_route(
    const Context& context,
    std::function<nlohmann::json(const Context&, const httplib::Request&, std::stop_token)> fn);

// A query or form value: nullopt when absent or empty.
std::optional<std::string> param(const httplib::Request& req, const std::string& name);
// An integer value within [min, max], `fallback` when absent; std::invalid_argument naming
// the parameter when it is not one.
int64_t int_param(const httplib::Request& req, const std::string& name, int64_t fallback,
                  int64_t min, int64_t max);
// The id captured by a route's regex group `group`, e.g. /sessions/(\d+).
int64_t id_match(const httplib::Request& req, std::size_t group = 1);
// The sessions filter of a list's query: sensor, status, procedure, tag, from, to.
app::SessionFilter session_filter(const httplib::Request& req);

void add_api_routes(httplib::Server& server, const Context& context);
void add_page_routes(httplib::Server& server, const Context& context);
void add_edit_routes(httplib::Server& server, const Context& context);
void add_compare_routes(httplib::Server& server, const Context& context);
void add_batch_routes(httplib::Server& server, const Context& context);  // batch_page.cpp
void add_live_routes(httplib::Server& server, const Context& context);
// What a reviewer does with a fit (review_actions.cpp): download its exports, open its report
// and certificate, on every server; accept it, only on an editing one.
void add_review_routes(httplib::Server& server, const Context& context);

}  // namespace rig::web
