// The pages: the sessions list at / and a session at /sessions/ID. Each reads what the JSON
// API reads (rig::app's summaries, steps, fits and report model) and lays it out; the report
// of the chosen fit is the HTML report's own sections, inline.
#include <nlohmann/json.hpp>

#include "page.h"
#include "review_actions.h"
#include "rig/app/common/cancel.h"
#include "rig/app/common/display_text.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/batch.h"
#include "rig/app/review/compare.h"
#include "rig/app/review/report.h"
#include "rig/app/review/report_html.h"
#include "rig/app/review/sessions.h"
#include "rig/solver/fit.h"

namespace rig::web {

namespace {

using app::Html;

constexpr int64_t kStepsPerPage = 200;
constexpr int64_t kMaxReadingPage = 1000;  // rows of the report's reading table a page

std::string steps_text(const app::SessionSummary& s) {
  if (s.steps_completed == s.steps) return std::to_string(s.steps);
  return std::to_string(s.steps_completed) + "/" + std::to_string(s.steps);
}

void tags_inline(Html& h, const std::vector<std::string>& tags) {
  for (const auto& tag : tags) h.element("span", tag, {{"class", "tag"}});
}

// Previous / next links of a paged list, keeping its other parameters.
void pager(Html& h, const std::string& path, std::vector<std::pair<std::string, std::string>> keep,
           int64_t offset, int64_t limit, int64_t total, std::string_view what) {
  h.open("div", {{"class", "pager"}});
  const int64_t last = std::min(total, offset + limit);
  h.element("span",
            total == 0 ? "no " + std::string(what)
                       : std::string(what) + " " + std::to_string(offset + 1) + " to " +
                             std::to_string(last) + " of " + std::to_string(total),
            {{"class", "count"}});
  keep.emplace_back("limit", std::to_string(limit));
  const auto link = [&](int64_t at, std::string_view text, std::string_view rel) {
    auto pairs = keep;
    pairs.emplace_back("offset", at ? std::to_string(at) : "");
    h.element("a", text, {{"href", path + query_string(pairs)}, {"rel", rel}});
  };
  if (offset > 0) link(std::max<int64_t>(0, offset - limit), "previous", "prev");
  if (last < total) link(offset + limit, "next", "next");
  h.close("div");
}

void filter_form(Html& h, const app::SessionFilter& f, int64_t limit) {
  h.open("form", {{"class", "filters"}, {"method", "get"}, {"action", "/"}});
  const auto input = [&](std::string_view label, std::string_view name,
                         const std::optional<std::string>& value, std::string_view type) {
    h.open("label").text(label);
    h.open("input", {{"name", name}, {"type", type}, {"value", value.value_or("")}});
    h.close("label");
  };
  input("sensor", "sensor", f.sensor, "search");
  h.open("label").text("status").open("select", {{"name", "status"}});
  for (const std::string_view s :
       {"", "created", "running", "completed", "interrupted", "failed"}) {
    if (f.status && *f.status == s)
      h.open("option", {{"value", s}, {"selected", "selected"}});
    else
      h.open("option", {{"value", s}});
    h.text(s.empty() ? "any" : s).close("option");
  }
  h.close("select").close("label");
  input("procedure", "procedure", f.procedure, "search");
  input("tag", "tag", f.tag, "search");
  input("from", "from", f.from_date, "date");
  input("to", "to", f.to_date, "date");
  h.open("input", {{"type", "hidden"}, {"name", "limit"}, {"value", std::to_string(limit)}});
  h.raw("<button type=\"submit\">Filter</button>");
  h.element("a", "clear", {{"href", "/"}});
  h.close("form");
}

// "The" fit of a session (the accepted one, else the latest) in its standing's colour, with
// the standing in full (who, when, the gates' reasons) as its tooltip and, when the gates
// failed, in the cell.
void fit_cells(Html& h, const std::optional<app::FitBrief>& fit) {
  if (!fit) {
    h.element("td", "-").element("td", "-", {{"class", "num"}});
    return;
  }
  const bool failed = !fit->reasons.empty();
  h.open("td",
         {{"class", "fit " + app::standing_class(fit->standing)}, {"title", fit->standing_text}});
  h.text(std::to_string(fit->id) + " " + fit->model + ", " +
         std::string(app::to_string(fit->standing)));
  if (failed) h.element("div", fit->standing_text, {{"class", "reasons"}});
  h.close("td");
  h.element("td", number(fit->after_rms_nT, 1), {{"class", "num"}});
}

void sessions_page(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const app::SessionFilter filter = session_filter(req);
  const app::SessionPageRequest page{int_param(req, "offset", 0, 0, INT64_MAX),
                                     int_param(req, "limit", 50, 1, app::kMaxSessionPage)};
  const app::SessionList list = app::find_sessions(store, filter, page);

  Html h;
  h.element("h1", "Sessions");
  filter_form(h, filter, page.limit);
  const std::vector<std::pair<std::string, std::string>> keep = {
      {"sensor", filter.sensor.value_or("")},       {"status", filter.status.value_or("")},
      {"procedure", filter.procedure.value_or("")}, {"tag", filter.tag.value_or("")},
      {"from", filter.from_date.value_or("")},      {"to", filter.to_date.value_or("")}};
  pager(h, "/", keep, page.offset, page.limit, list.total, "sessions");
  h.open("table", {{"class", "sessions"}, {"id", "sessions"}}).open("thead").open("tr");
  for (const char* title : {"id", "created", "source", "procedure", "sensor", "operator", "status",
                            "steps", "readings", "fit", "after RMS nT", "newer candidate", "tags"})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& s : list.sessions) {
    const db::SessionRecord& r = s.record;
    const std::string href = "/sessions/" + std::to_string(r.id);
    h.open("tr", {{"data-session", std::to_string(r.id)}});
    h.open("td", {{"class", "num"}})
        .element("a", std::to_string(r.id), {{"href", href}})
        .close("td");
    h.element("td", r.created);
    h.element("td", r.source);
    const std::string procedure = r.procedure ? db::procedure_name(*r.procedure) : "";
    h.element("td", procedure.empty() ? "-" : procedure);
    h.element("td", r.sensor.value_or("-"));
    h.element("td", r.operator_name.value_or("-"));
    h.element("td", db::to_string(r.status));
    h.element("td", steps_text(s), {{"class", "num"}});
    h.element("td", std::to_string(s.readings), {{"class", "num"}});
    fit_cells(h, s.fits.fit);
    if (const auto& newer = s.fits.newer_candidate)
      h.element("td",
                "fit " + std::to_string(newer->id) + ", after RMS " +
                    number(newer->after_rms_nT, 1) + " nT, " + newer->standing_text,
                {{"class", "newer " + app::standing_class(newer->standing)}});
    else
      h.element("td", "-");
    h.open("td");
    tags_inline(h, s.tags);
    h.close("td").close("tr");
  }
  h.close("tbody").close("table");
  send_page(res, c, "Sessions", h);
}

void definition(Html& h, std::string_view term, const std::optional<std::string>& value) {
  if (!value) return;
  h.element("dt", term).element("dd", *value);
}

void session_header(Html& h, const app::SessionSummary& summary,
                    const std::optional<app::BatchPlace>& batch) {
  const db::SessionRecord& s = summary.record;
  h.element("h1", "Session " + std::to_string(s.id) + (s.sensor ? ", sensor " + *s.sensor : ""));
  if (s.source == "run")
    h.open("p")
        .element(
            "a",
            s.status == db::SessionStatus::kRunning ? "watch the run live" : "the run's live page",
            {{"href", "/sessions/" + std::to_string(s.id) + "/live"}})
        .close("p");
  h.open("dl", {{"class", "session"}});
  definition(h, "created", s.created);
  definition(h, "source", s.source);
  definition(h, "status",
             std::string(db::to_string(s.status)) +
                 (s.status_reason ? " (" + *s.status_reason + ")" : ""));
  definition(h, "sensor", s.sensor);
  if (batch) {
    // A batch member: the batch's page, its siblings side by side (issue 29).
    const std::string id = std::to_string(batch->batch_id);
    h.element("dt", "batch")
        .open("dd", {{"id", "batch"}})
        .element("a", "batch " + id, {{"href", "/batches/" + id}})
        .text(", slot " + batch->slot)
        .close("dd");
  }
  definition(h, "operator", s.operator_name);
  definition(h, "file", s.source_file);
  definition(h, "sha256", s.source_sha256);
  definition(h, "host", s.host);
  definition(h, "rig version", s.tool_version);
  definition(h, "steps", steps_text(summary));
  definition(h, "readings",
             std::to_string(summary.readings) + " (" + std::to_string(summary.pairs) +
                 " reference/carrier pairs)");
  if (const auto& fit = summary.fits.fit) {
    h.element("dt", "fit")
        .element("dd", app::fit_brief_text(*fit),
                 {{"class", "fit " + app::standing_class(fit->standing)}, {"id", "the-fit"}});
  }
  if (const auto& newer = summary.fits.newer_candidate) {
    h.element("dt", "newer candidate")
        .element("dd", app::fit_brief_text(*newer),
                 {{"class", "newer " + app::standing_class(newer->standing)},
                  {"id", "newer-candidate"}});
  }
  h.close("dl");
  h.open("section", {{"id", "tags"}}).element("h2", "Tags and notes").open("p");
  if (summary.tags.empty()) h.element("span", "no tags", {{"class", "note"}});
  tags_inline(h, summary.tags);
  h.close("p");
  if (s.notes)
    h.element("div", *s.notes, {{"class", "notes"}, {"id", "notes"}});
  else
    h.element("p", "no notes", {{"class", "note"}});
  h.close("section");
}

void edit_forms(Html& h, const Context& c, const app::SessionSummary& summary) {
  const std::string base = "/sessions/" + std::to_string(summary.record.id);
  h.open("section", {{"id", "manage"}}).element("h2", "Manage");
  const auto form = [&](std::string_view action) {
    h.open("form", {{"class", "edit"}, {"method", "post"}, {"action", base + std::string(action)}});
    csrf_field(h, c);
    // Which session the page showed: a post from a stale page never acts on another (edit.cpp).
    h.open("input", {{"type", "hidden"}, {"name", "uuid"}, {"value", summary.record.uuid}});
  };
  form("/tags");
  h.open("label").text("add tags (space-separated)");
  h.open("input", {{"name", "add"}, {"type", "text"}}).close("label");
  h.open("label").text("remove tags");
  h.open("input", {{"name", "remove"}, {"type", "text"}}).close("label");
  h.raw("<button type=\"submit\">Save tags</button>").close("form");
  form("/notes");
  h.open("label").text("notes");
  h.open("textarea", {{"name", "notes"}, {"rows", "3"}, {"cols", "60"}})
      .text(summary.record.notes.value_or(""))
      .close("textarea")
      .close("label");
  h.raw("<button type=\"submit\">Save notes</button>").close("form");
  form("/sensor");
  h.open("label").text("sensor serial");
  h.open("input",
         {{"name", "sensor"}, {"type", "text"}, {"value", summary.record.sensor.value_or("")}})
      .close("label");
  h.raw("<button type=\"submit\">Correct the serial</button>").close("form");
  h.open("div", {{"class", "danger"}});
  form("/delete");
  h.open("label").text("delete this session, its steps, samples, fits and events");
  h.open("span").open("input", {{"type", "checkbox"}, {"name", "confirm"}, {"value", "yes"}});
  h.text(" yes, delete session " + std::to_string(summary.record.id)).close("span").close("label");
  h.raw("<button type=\"submit\">Delete</button>").close("form").close("div");
  h.close("section");
}

// The fit the page shows: ?fit=N, else the accepted one, else the latest.
std::optional<int64_t> shown_fit(const httplib::Request& req, const db::Store& store,
                                 int64_t session) {
  if (const auto given = param(req, "fit")) return int_param(req, "fit", 0, 1, INT64_MAX);
  return app::preferred_fit(store, session);
}

std::string rms_text(const nlohmann::json& value) {
  return value.is_null() ? "-" : number(value.get<double>(), 1);
}

void fits_section(Html& h, int64_t session, const std::vector<db::FitRecord>& records,
                  std::optional<int64_t> shown) {
  const nlohmann::json fits = app::fits_json(records);
  h.open("section", {{"id", "fits"}}).element("h2", "Fits");
  if (fits.empty()) {
    h.element("p", "no fits yet (rig fit " + std::to_string(session) + ")", {{"class", "note"}});
    h.close("section");
    return;
  }
  h.open("table", {{"class", "fits"}}).open("thead").open("tr");
  for (const char* title : {"fit", "model", "loss", "created", "n fit", "n test", "after fit nT",
                            "after test nT", "after cv nT", "condition", "status", ""})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (std::size_t i = 0; i < records.size(); ++i) {
    const nlohmann::json& f = fits[i];
    const int64_t id = records[i].id;
    const app::FitStanding standing = app::fit_standing(records[i]);
    // A row is green only for an accepted fit whose gates passed (issue 23).
    std::string css = standing == app::FitStanding::kAccepted          ? "accepted"
                      : standing == app::FitStanding::kGatesOverridden ? "overridden"
                                                                       : "";
    if (shown && *shown == id) css += css.empty() ? "selected" : " selected";
    h.open("tr", {{"class", css}, {"data-fit", std::to_string(id)}});
    h.element("td", std::to_string(id), {{"class", "num"}});
    h.element("td", f["model"].get<std::string>());
    h.element("td", f["loss"].get<std::string>());
    h.element("td", f["created"].get<std::string>());
    h.element("td", std::to_string(f["n_fit"].get<int>()), {{"class", "num"}});
    h.element("td", std::to_string(f["n_test"].get<int>()), {{"class", "num"}});
    h.element("td", rms_text(f["after_rms_fit_nT"]), {{"class", "num"}});
    h.element("td", rms_text(f["after_rms_test_nT"]), {{"class", "num"}});
    h.element("td", rms_text(f["after_rms_cv_nT"]), {{"class", "num"}});
    h.element("td", number(f["condition_number"].get<double>(), 1), {{"class", "num"}});
    h.element("td", app::standing_text(records[i]), {{"class", app::standing_class(standing)}});
    h.open("td").element("a", "report",
                         {{"href", "/sessions/" + std::to_string(session) +
                                       "?fit=" + std::to_string(id) + "#report"}});
    if (shown && *shown != id)
      h.raw(" ").element(
          "a", "compare",
          {{"href",
            "/compare" +
                query_string({{"a", std::to_string(session) + ":" + std::to_string(*shown)},
                              {"b", std::to_string(session) + ":" + std::to_string(id)}})}});
    h.close("td").close("tr");
  }
  h.close("tbody").close("table");
  if (shown) {
    // Another session's fit (of the same sensor) beside this one.
    h.open("form", {{"class", "edit"}, {"method", "get"}, {"action", "/compare"}});
    h.open("input", {{"type", "hidden"},
                     {"name", "a"},
                     {"value", std::to_string(session) + ":" + std::to_string(*shown)}});
    h.open("label").text("compare fit " + std::to_string(*shown) + " with SESSION[:FIT]");
    h.open("input", {{"name", "b"}, {"type", "text"}}).close("label");
    h.raw("<button type=\"submit\">Compare</button>").close("form");
  }
  h.close("section");
}

void steps_section(Html& h, const db::Store& store, const app::SessionSummary& summary,
                   const httplib::Request& req) {
  const int64_t id = summary.record.id;
  const int64_t offset = int_param(req, "offset", 0, 0, INT64_MAX);
  const int64_t limit = int_param(req, "limit", kStepsPerPage, 1, 10000);
  // One step beyond the page: the "unstable" events after the page's last step belong to it.
  std::vector<db::StepRecord> steps;
  app::visit_session_steps(store, id, {offset, limit + 1},
                           [&steps](const db::StepRecord& step) { steps.push_back(step); });
  const std::vector<int> attempts = app::unstable_attempts(steps, store.events(id));
  if (static_cast<int64_t>(steps.size()) > limit) steps.pop_back();

  h.open("section", {{"id", "steps"}}).element("h2", "Steps and readings");
  pager(h, "/sessions/" + std::to_string(id), {{"fit", param(req, "fit").value_or("")}}, offset,
        limit, summary.steps, "steps");
  h.open("table", {{"class", "steps"}}).open("thead").open("tr");
  for (const char* title : {"#", "phase", "label", "set", "commanded phi gamma theta deg",
                            "measured phi gamma theta deg", "field nT (x y z)", "|F| nT",
                            "sample std nT (x y z)", "samples", "retries", "status"})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  const auto axes = app::session_axes(summary.record);  // headings in [0, 360) (issue 26)
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const db::StepRecord& s = steps[i];
    const int retries = std::max(0, attempts[i] - (s.unstable ? 1 : 0));
    h.open("tr",
           {{"data-step", std::to_string(s.id)}, {"class", s.unstable ? "unstable-row" : ""}});
    h.element("td", std::to_string(s.index + 1), {{"class", "num"}});
    h.element("td", s.phase);
    h.element("td", s.label);
    h.element("td", solver::to_string(s.set));
    h.element("td", app::angles_text(s.commanded, axes), {{"class", "num"}});
    h.element("td", s.measured ? app::angles_text(*s.measured, axes) : "-", {{"class", "num"}});
    h.element("td", vector_text(s.mean_nT, 1), {{"class", "num"}});
    h.element("td", number(s.mean_nT ? std::optional<double>(s.mean_nT->norm()) : s.total_nT, 1),
              {{"class", "num"}});
    h.element("td", vector_text(s.stddev_nT, 2), {{"class", "num"}});
    h.element("td", std::to_string(s.sample_count), {{"class", "num"}});
    h.element("td", std::to_string(retries), {{"class", "num"}});
    h.open("td").text(db::to_string(s.status));
    if (s.unstable) h.raw(" ").element("span", "UNSTABLE", {{"class", "unstable"}});
    h.close("td").close("tr");
  }
  h.close("tbody").close("table").close("section");
}

void session_page(const Context& c, const httplib::Request& req, httplib::Response& res,
                  std::stop_token stop) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const int64_t id = id_match(req);
  const app::SessionSummary summary = app::session_summary(store, id);
  const std::vector<db::FitRecord> fits = store.fits(id, db::FitReadings::kWithout);
  const std::optional<int64_t> shown = shown_fit(req, store, id);

  Html h;
  session_header(h, summary, app::batch_place(store, id));
  if (c.options.allow_edit) edit_forms(h, c, summary);
  fits_section(h, id, fits, shown);
  review_section(h, c, summary, fits, shown);
  steps_section(h, store, summary, req);
  if (shown) {
    // The readings from the store a block at a time as the sections are drawn (issue 25).
    const app::Report report = app::load_report(store, id, *shown, db::FitReadings::kWithout);
    app::throw_if_cancelled(stop);
    h.open("div", {{"class", "report"}, {"id", "report"}});
    h.element("h2", "Report of fit " + std::to_string(*shown));
    // The reading table a page at a time (the steps section's own pager has offset= and
    // limit=); the figures and summaries are of every reading.
    app::ReadingPage page;
    page.offset = int_param(req, "reading_offset", 0, 0, INT64_MAX);
    page.limit = int_param(req, "reading_limit", page.limit, 1, kMaxReadingPage);
    page.link = "/sessions/" + std::to_string(id) + "?fit=" + std::to_string(*shown) + "&";
    h.raw(app::render_report_sections(report, store, std::nullopt, c.options.software_version, page,
                                      stop));
    h.close("div");
  }
  send_page(res, c, "Session " + std::to_string(id), h);
}

}  // namespace

void add_page_routes(httplib::Server& server, const Context& context) {
  server.Get("/", page_route(context, sessions_page));
  server.Get(R"(/sessions/(\d+))", heavy_page_route(context, session_page));
}

}  // namespace rig::web
