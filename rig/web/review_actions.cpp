// What a reviewer does with a fit from the browser (issue 26), each the same rig::app call as
// the command's:
//   GET  /sessions/ID/export?fit=N&format=F&...  rig export ID --fit N --format F ... as a
//        download (Content-Disposition: attachment, export_file_name), the same bytes;
//   GET  /sessions/ID/report.html?fit=N          rig report ID --fit N --format html;
//   GET  /sessions/ID/certificate.html?fit=N     rig certificate ID --fit N (choose_release_fit:
//        the accepted fit; another is refused with the command's message);
//   GET  /sessions/ID/accept?fit=N, POST /sessions/ID/accept   rig accept ID --fit N [--force
//        --reason TEXT], a confirmation with the fit's standing and the gates' reasons first;
//        only with --allow-edit, and the POST checked as every write is (edit.cpp).
// The downloads, the report and the certificate read only, so every server offers them.
#include "review_actions.h"

#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>

#include "edit.h"
#include "rig/app/common/cancel.h"
#include "rig/app/export/certificate.h"
#include "rig/app/export/export_request.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/report_html.h"

namespace rig::web {

namespace {

using app::Html;

std::string session_url(int64_t session) { return "/sessions/" + std::to_string(session); }

std::optional<int64_t> fit_param(const httplib::Request& req) {
  if (!param(req, "fit")) return std::nullopt;
  return int_param(req, "fit", 0, 1, INT64_MAX);
}

std::optional<int> small_param(const httplib::Request& req, const std::string& name) {
  if (!param(req, name)) return std::nullopt;
  return static_cast<int>(int_param(req, name, 0, INT32_MIN, INT32_MAX));
}

std::optional<double> number_param(const httplib::Request& req, const std::string& name) {
  const auto text = param(req, name);
  if (!text) return std::nullopt;
  double value = 0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size())
    throw std::invalid_argument(name + ": '" + *text + "' is not a number");
  return value;
}

// The query's fields under the names of `rig export`'s options (without their dashes' "--").
app::ExportRequest export_request(const httplib::Request& req) {
  app::ExportRequest r;
  r.fit = fit_param(req);
  r.format = param(req, "format").value_or("");
  r.force = param(req, "force") == "yes";
  r.instance = small_param(req, "instance");
  r.units = param(req, "units");
  r.lsb_per_gauss = number_param(req, "lsb-per-unit");
  r.symbol_prefix = param(req, "symbol-prefix");
  r.c_type = param(req, "type");
  r.orientation = param(req, "orientation");
  r.vehicle_id = small_param(req, "vehicle-id");
  return r;
}

std::string_view content_type(app::ExportFormat format) {
  switch (format) {
    case app::ExportFormat::kJson:
      return "application/json";
    case app::ExportFormat::kCsv:
      return "text/csv; charset=utf-8";
    default:
      return "text/plain; charset=utf-8";
  }
}

void export_download(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const app::ExportRequest request = export_request(req);
  const app::ExportPlan plan = app::plan_export(request);
  const db::Store store = c.open(app::StoreAccess::kRead);
  const app::ExportFile file = app::make_export(store, id_match(req), request, plan);
  // The name is of [A-Za-z0-9._-] only (export_file_name): nothing to quote or escape.
  res.set_header("Content-Disposition", "attachment; filename=\"" + file.file_name + "\"");
  res.set_content(file.text, std::string(content_type(plan.format)));
}

// A whole document of rig::app's (the report, the certificate): inline CSS and SVG, no script.
void send_document(httplib::Response& res, std::string html) {
  res.set_header("Content-Security-Policy",
                 "default-src 'none'; style-src 'unsafe-inline'; img-src data:; "
                 "form-action 'none'; frame-ancestors 'none'; base-uri 'none'");
  res.set_content(std::move(html), "text/html; charset=utf-8");
}

void report_document(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const app::Report report =
      app::load_report(store, id_match(req), fit_param(req), db::FitReadings::kWithout);
  send_document(res,
                app::render_report_html(report, store, std::nullopt, c.options.software_version));
}

void certificate_document(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const app::Certificate certificate =
      app::make_certificate(store, id_match(req), c.options.software_version, {fit_param(req)});
  send_document(res, app::render_certificate_html(certificate));
}

std::string fit_query(int64_t session, int64_t fit, std::string_view what) {
  return session_url(session) + "/" + std::string(what) +
         query_string({{"fit", std::to_string(fit)}});
}

// The confirmation: what is about to be accepted, as `rig fits` tells it, and for a fit the
// gates rejected, the force and the reason that rig accept asks for.
void accept_page(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const int64_t session = id_match(req);
  const auto fit_id = fit_param(req);
  if (!fit_id) throw std::invalid_argument("fit: which fit to accept (?fit=N)");
  const db::FitRecord fit = store.fit(session, *fit_id, db::FitReadings::kWithout);
  const app::FitStanding standing = app::fit_standing(fit);
  const auto accepted = store.accepted_fit(session, db::FitReadings::kWithout);
  const nlohmann::json row = app::fits_json({fit}).at(0);
  Html h;
  h.element("h1", "Accept fit " + std::to_string(fit.id) + " of session " +
                      std::to_string(session) + "?");
  h.element("p", app::standing_text(fit),
            {{"class", "status " + app::standing_class(standing)}, {"id", "accept-standing"}});
  if (!fit.reasons.empty()) {
    h.element("p", "The quality gates rejected it:");
    h.open("ul", {{"id", "accept-reasons"}});
    for (const auto& reason : fit.reasons) h.element("li", reason);
    h.close("ul");
  }
  h.open("dl", {{"class", "session"}});
  for (const char* key : {"model", "loss", "created"})
    h.element("dt", key).element("dd", row[key].get<std::string>());
  for (const auto& [key, title] : {std::pair{"after_rms_fit_nT", "after RMS, fit set"},
                                   std::pair{"after_rms_test_nT", "after RMS, test set"},
                                   std::pair{"after_rms_cv_nT", "after RMS, cross-validated"}})
    h.element("dt", title)
        .element("dd", row[key].is_null() ? "-" : number(row[key].get<double>(), 1) + " nT");
  h.close("dl");
  if (accepted && accepted->id != fit.id)
    h.element("p", "Fit " + std::to_string(accepted->id) + " is the accepted one now (" +
                       app::standing_text(*accepted) + "); it becomes a candidate again.");
  if (standing == app::FitStanding::kAccepted || standing == app::FitStanding::kGatesOverridden)
    h.element("p", "It is already the accepted fit: accepting it again records who and when.",
              {{"class", "note"}});
  h.open("form", {{"class", "edit"},
                  {"method", "post"},
                  {"action", session_url(session) + "/accept"},
                  {"id", "accept-form"}});
  csrf_field(h, c);
  h.open("input", {{"type", "hidden"}, {"name", "uuid"}, {"value", store.session(session).uuid}});
  h.open("input", {{"type", "hidden"}, {"name", "fit"}, {"value", std::to_string(fit.id)}});
  h.open("label").text("accepted by (default: this client's address)");
  h.open("input", {{"name", "by"}, {"type", "text"}}).close("label");
  if (standing == app::FitStanding::kRejected) {
    h.open("label").open("span");
    h.open("input",
           {{"type", "checkbox"}, {"name", "force"}, {"value", "yes"}, {"required", "required"}});
    h.text(" accept it over its failed gates").close("span").close("label");
    h.open("label").text("why (required; kept in the session's events)");
    h.open("textarea",
           {{"name", "reason"}, {"rows", "2"}, {"cols", "60"}, {"required", "required"}})
        .close("textarea")
        .close("label");
  }
  h.raw("<button type=\"submit\" id=\"accept-confirm\">Accept fit " + std::to_string(fit.id) +
        "</button>");
  h.close("form");
  h.open("p").element("a", "Back to the session, nothing accepted",
                      {{"href", session_url(session) +
                                    query_string({{"fit", std::to_string(fit.id)}}) + "#review"}});
  h.close("p");
  send_page(res, c, "Accept fit " + std::to_string(fit.id), h);
}

std::string accept_posted(const Context&, const httplib::Request& req, const Form& form,
                          db::Store& store) {
  const int64_t session = id_match(req);
  int64_t fit = 0;
  const std::string text = form.value("fit");
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), fit);
  if (error != std::errc() || end != text.data() + text.size() || fit < 1)
    throw std::invalid_argument("fit: '" + text + "' is not a fit id");
  const std::string by = form.value("by").empty() ? who(req) : form.value("by");
  app::accept_fit(store, session, fit, by, form.value("force") == "yes", form.value("reason"));
  return session_url(session) + query_string({{"fit", std::to_string(fit)}}) + "#review";
}

}  // namespace

void review_section(Html& h, const Context& c, const app::SessionSummary& summary,
                    const std::vector<db::FitRecord>& fits, std::optional<int64_t> shown) {
  const auto fit = std::find_if(fits.begin(), fits.end(),
                                [&](const db::FitRecord& f) { return shown && f.id == *shown; });
  if (fit == fits.end()) return;
  const int64_t session = summary.record.id;
  const app::FitStanding standing = app::fit_standing(*fit);
  const std::string id = std::to_string(fit->id);
  h.open("section", {{"id", "review"}}).element("h2", "Review fit " + id);
  h.element("p", app::standing_text(*fit), {{"class", "status " + app::standing_class(standing)}});
  h.open("p").text("Open: ");
  h.element("a", "the HTML report",
            {{"href", fit_query(session, fit->id, "report.html")}, {"id", "open-report"}});
  h.text(" | ");
  h.element(
      "a", "the certificate",
      {{"href", fit_query(session, fit->id, "certificate.html")}, {"id", "open-certificate"}});
  if (standing != app::FitStanding::kAccepted)
    h.element("span", " (issued for the accepted fit only, as rig certificate)",
              {{"class", "note"}});
  h.close("p");
  h.open("p").text("Download: ");
  for (const app::ExportFormat format : app::kExportFormats) {
    const std::string name(app::to_string(format));
    h.element("a", name,
              {{"href",
                session_url(session) + "/export" + query_string({{"fit", id}, {"format", name}})},
               {"class", "download"},
               {"data-format", name}})
        .text(" ");
  }
  h.element("span",
            "(rig export's defaults; the firmware formats take the accepted fit only, as rig "
            "export does)",
            {{"class", "note"}});
  h.close("p");
  // Every option of rig export, under its name; empty fields are not sent as values.
  h.open("form", {{"class", "edit"},
                  {"method", "get"},
                  {"action", session_url(session) + "/export"},
                  {"id", "export-form"}});
  h.open("input", {{"type", "hidden"}, {"name", "fit"}, {"value", id}});
  h.open("label").text("format").open("select", {{"name", "format"}});
  for (const app::ExportFormat format : app::kExportFormats)
    h.element("option", app::to_string(format), {{"value", app::to_string(format)}});
  h.close("select").close("label");
  for (const char* option : {"instance", "units", "lsb-per-unit", "symbol-prefix", "type",
                             "orientation", "vehicle-id"}) {
    h.open("label").text(option);
    h.open("input", {{"name", option}, {"type", "text"}, {"size", "8"}}).close("label");
  }
  h.open("label").open("span");
  h.open("input", {{"type", "checkbox"}, {"name", "force"}, {"value", "yes"}});
  h.text(" force (rig export --force)").close("span").close("label");
  h.raw("<button type=\"submit\">Download</button>").close("form");
  if (c.options.allow_edit)
    h.open("p")
        .element("a", "Accept fit " + id + "...",
                 {{"href", fit_query(session, fit->id, "accept")}, {"id", "accept-fit"}})
        .close("p");
  h.close("section");
}

void add_review_routes(httplib::Server& server, const Context& context) {
  // Each reads every reading of a fit: under the cap of heavy requests (heavy.h). Their work
  // is not yet cut into blocks that check the stop token; a stop is seen before it starts.
  const auto heavy =
      [&context](void (*fn)(const Context&, const httplib::Request&, httplib::Response&)) {
        return heavy_page_route(context, [fn](const Context& c, const httplib::Request& req,
                                              httplib::Response& res, std::stop_token stop) {
          app::throw_if_cancelled(stop);
          fn(c, req, res);
        });
      };
  server.Get(R"(/sessions/(\d+)/export)", heavy(export_download));
  server.Get(R"(/sessions/(\d+)/report\.html)", heavy(report_document));
  server.Get(R"(/sessions/(\d+)/certificate\.html)", heavy(certificate_document));
  if (!context.options.allow_edit) return;
  server.Get(R"(/sessions/(\d+)/accept)", page_route(context, accept_page));
  server.Post(R"(/sessions/(\d+)/accept)", write_route(context, accept_posted));
}

}  // namespace rig::web
