// A batch run's sensors (issue 29): /batches/ID (one row per sensor, with links to each
// session) and /api/batches/ID (app::batch_json). The model is app::batch_view's; this only
// renders it.
#include <nlohmann/json.hpp>

#include "page.h"
#include "rig/app/review/batch.h"

namespace rig::web {

namespace {

std::string nT(const std::optional<double>& v) {
  if (!v) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", *v);
  return text;
}

void batch_page(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const app::BatchView view = app::batch_view(store, id_match(req));
  app::Html h;
  h.element("h1", "Batch " + std::to_string(view.batch.id));
  h.element("p", view.batch.created + (view.batch.host ? " on " + *view.batch.host : "") + ", " +
                     std::to_string(view.rows.size()) + " sensors");
  h.open("table", {{"id", "batch"}}).open("tr");
  for (const char* head : {"slot", "serial", "session", "status", "fit", "verdict", "after RMS nT",
                           "b_x nT", "b_y nT", "b_z nT", "outliers"})
    h.element("th", head);
  h.close("tr");
  for (const auto& r : view.rows) {
    const auto b = [&](int k) {
      return r.offset_nT ? std::optional((*r.offset_nT)(k)) : std::nullopt;
    };
    std::string outliers;
    for (const auto& o : r.outliers) outliers += (outliers.empty() ? "" : "; ") + o;
    const std::string session = std::to_string(r.session_id);
    h.open("tr", {{"data-session", session}, {"class", r.outliers.empty() ? "" : "outlier"}});
    h.element("td", r.slot).element("td", r.serial.value_or("-"));
    h.open("td").element("a", session, {{"href", "/sessions/" + session}}).close("td");
    h.element("td", db::to_string(r.status));
    h.element("td", r.fit ? std::to_string(r.fit->id) : "-").element("td", r.verdict);
    h.element("td", nT(r.after_rms_nT));
    for (int k = 0; k < 3; ++k) h.element("td", nT(b(k)));
    h.element("td", outliers.empty() ? "-" : outliers).close("tr");
  }
  h.close("table");
  send_page(res, c, "Batch " + std::to_string(view.batch.id), h);
}

}  // namespace

void add_batch_routes(httplib::Server& server, const Context& context) {
  server.Get(R"(/batches/(\d+))", page_route(context, batch_page));
  server.Get(R"(/api/batches/(\d+))",
             json_route(context, [](const Context& c, const httplib::Request& req) {
               const db::Store store = c.open(app::StoreAccess::kRead);
               return app::batch_json(app::batch_view(store, id_match(req)));
             }));
}

}  // namespace rig::web
