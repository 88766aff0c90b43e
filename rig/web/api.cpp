// The JSON API under /api/: the objects of the command line's --json, from the same rig::app
// renderers (session_json, step_json, fits_json, report_json), so that a program reads one
// shape whichever front end it asks.
//
//   GET /api/sessions?sensor=&status=&procedure=&tag=&from=&to=&offset=&limit=
//   GET /api/sessions/ID                          rig show --json, without the steps
//   GET /api/sessions/ID/steps?offset=&limit=     its steps, a page at a time
//   GET /api/sessions/ID/fits                     rig fits --json
//   GET /api/sessions/ID/report                   rig report --json (the accepted fit, else the
//   latest) GET /api/sessions/ID/fits/N/report            rig report --json --fit N
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "rig/app/common/cancel.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/report.h"
#include "rig/app/review/session_admin.h"
#include "rig/app/review/sessions.h"
#include "routes.h"

namespace rig::web {

namespace {

using nlohmann::json;

constexpr int64_t kMaxStepPage = 10000;

// GET .../report: the fit found (or the JSON error) before the first byte, then the report
// written chunk by chunk as the client reads it (app::write_report_json), not a DOM of every
// reading; a client that goes away ends the writing.
// The report streamed (app::write_report_json): under the cap of heavy requests for as long as
// it is written, its place kept by the chunked provider; the stream ends at a stop (the client
// gone, the server stopping) between blocks of readings, or when the client reads no more.
httplib::Server::Handler report_route(const Context& context, bool fit_in_path) {
  return [&context, fit_in_path](const httplib::Request& req, httplib::Response& res) {
    const std::shared_ptr<HeavyRequests::Slot> slot = enter_heavy(context, req, res);
    if (!slot) return;
    std::shared_ptr<const app::Report> report;
    try {
      const db::Store store = context.open(app::StoreAccess::kRead);
      const std::optional<int64_t> fit =
          fit_in_path ? std::optional<int64_t>(id_match(req, 2)) : std::nullopt;
      report = std::make_shared<const app::Report>(
          app::load_report(store, id_match(req), fit, db::FitReadings::kWithout));
      app::throw_if_cancelled(slot->token());
    } catch (...) {
      const Failure failure = current_failure();
      send_json(res, {{"error", failure.message}, {"status", failure.status}}, failure.status);
      return;
    }
    res.status = 200;
    res.set_chunked_content_provider("application/json", [&context, report, slot, path = req.path](
                                                             std::size_t, httplib::DataSink& sink) {
      try {
        // The readings from the store a block at a time, on a connection of this thread's.
        const db::Store store = context.open(app::StoreAccess::kRead);
        if (!app::write_report_json(
                *report, store,
                [&sink](std::string_view piece) { return sink.write(piece.data(), piece.size()); },
                slot->token()))
          return false;  // the client went away
      } catch (const app::Cancelled&) {
        return false;  // stopped: the client hung up or the server stops
      } catch (...) {
        // The status went with the first byte: the stream ends short, and the cause is told
        // where the server's operator sees it (the store changed under the fit, a disk error).
        std::cerr << "rig serve: the report of " << path
                  << " ended before its end: " << current_failure().message << '\n';
        return false;
      }
      sink.done();
      return true;
    });
  };
}

}  // namespace

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  res.set_content(body.dump(2) + "\n", "application/json");
}

httplib::Server::Handler json_route(
    const Context& context, std::function<json(const Context&, const httplib::Request&)> fn) {
  return [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res) {
    try {
      send_json(res, fn(context, req));
    } catch (...) {
      const Failure failure = current_failure();
      send_json(res, {{"error", failure.message}, {"status", failure.status}}, failure.status);
    }
  };
}

httplib::Server::Handler heavy_json_route(
    const Context& context,
    std::function<json(const Context&, const httplib::Request&, std::stop_token)> fn) {
  return heavy_route(
      context, [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res,
                                              std::stop_token stop) {
        json_route(context, [&](const Context& c, const httplib::Request& r) {
          return fn(c, r, stop);
        })(req, res);
      });
}

app::SessionFilter session_filter(const httplib::Request& req) {
  return {param(req, "sensor"), param(req, "status"), param(req, "procedure"),
          param(req, "tag"),    param(req, "from"),   param(req, "to")};
}

void add_api_routes(httplib::Server& server, const Context& context) {
  server.Get(
      "/api/sessions", json_route(context, [](const Context& c, const httplib::Request& req) {
        const db::Store store = c.open(app::StoreAccess::kRead);
        const app::SessionPageRequest page{int_param(req, "offset", 0, 0, INT64_MAX),
                                           int_param(req, "limit", 50, 0, app::kMaxSessionPage)};
        return app::session_list_json(app::find_sessions(store, session_filter(req), page));
      }));
  server.Get(R"(/api/sessions/(\d+))",
             json_route(context, [](const Context& c, const httplib::Request& req) {
               const db::Store store = c.open(app::StoreAccess::kRead);
               return app::session_json(app::session_summary(store, id_match(req)));
             }));
  server.Get(R"(/api/sessions/(\d+)/steps)",
             json_route(context, [](const Context& c, const httplib::Request& req) {
               const db::Store store = c.open(app::StoreAccess::kRead);
               const int64_t id = id_match(req);
               const app::SessionSummary summary = app::session_summary(store, id);
               const app::StepPage page{int_param(req, "offset", 0, 0, INT64_MAX),
                                        int_param(req, "limit", 1000, 0, kMaxStepPage)};
               json steps = json::array();
               app::visit_session_steps(store, id, page, [&steps](const db::StepRecord& step) {
                 steps.push_back(app::step_json(step));
               });
               return json{{"session", id},
                           {"total", summary.steps},
                           {"offset", page.offset},
                           {"limit", *page.limit},
                           {"steps", steps}};
             }));
  server.Get(R"(/api/sessions/(\d+)/fits)",
             json_route(context, [](const Context& c, const httplib::Request& req) {
               const db::Store store = c.open(app::StoreAccess::kRead);
               const int64_t id = id_match(req);
               // The list's figures are the fits' summaries: no per-reading results needed.
               return json{{"session", id},
                           {"fits", app::fits_json(store.fits(id, db::FitReadings::kWithout))}};
             }));
  server.Get(R"(/api/sessions/(\d+)/report)", report_route(context, false));
  server.Get(R"(/api/sessions/(\d+)/fits/(\d+)/report)", report_route(context, true));
  // Anything else under /api/ is a JSON 404, not a page.
  server.Get(R"(/api/.*)",
             json_route(context, [](const Context&, const httplib::Request& req) -> json {
               throw db::NotFound("no such API path: " + req.path);
             }));
}

}  // namespace rig::web
