// A run, live: /sessions/ID/live shows what the run has committed so far (progress and ETA,
// where the table goes next, the coverage map, the reference's drift, the last step's samples
// and noise, the events), and its script asks /api/sessions/ID/live?after=N&wait_ms=M for what
// changed. The server answers when the run has stored a step beyond N (or stopped running), else
// after M ms: a page hears of each step when it is stored, without asking many times a second. The
// script writes what it gets as text (textContent), never as markup; the coverage map is
// rig::plot's SVG, parsed as an inert document.
#include "rig/app/run/live.h"

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "page.h"
#include "rig/app/common/display_text.h"

namespace rig::web {

namespace {

using app::Html;

// At most this many requests wait at once, so that waiting pages never take every thread of
// the server from the others; beyond it, a request is answered at once.
constexpr int kMaxWaiting = 4;
constexpr int64_t kMaxWaitMs = 10000;
constexpr auto kRecheck = std::chrono::milliseconds(150);

std::atomic<int> g_waiting{0};

bool may_change(db::SessionStatus status) {
  return status == db::SessionStatus::kRunning || status == db::SessionStatus::kCreated;
}

// The script of the live page, served from here (no file is read from disk).
constexpr std::string_view kLiveScript = R"js(// rig serve: the live run page (rig/web/live.cpp).
(function () {
  'use strict';
  const root = document.getElementById('live');
  const id = root.dataset.session;
  let after = Number(root.dataset.stored);
  let updates = 0;
  const text = (name, value) => {
    const el = document.getElementById(name);
    if (el) el.textContent = value;
  };
  const fmt = (v, d) => (v === null || v === undefined) ? '-' : Number(v).toFixed(d);
  const vec = (v, d) => v ? v.map((x) => fmt(x, d)).join(' ') : '-';
  const rows = (bodyId, items, cells) => {
    const old = document.getElementById(bodyId);
    const fresh = document.createElement('tbody');
    fresh.id = bodyId;
    for (const item of items) {
      const tr = document.createElement('tr');
      for (const c of cells(item)) {
        const td = document.createElement('td');
        td.textContent = c;
        tr.appendChild(td);
      }
      fresh.appendChild(tr);
    }
    old.replaceWith(fresh);
  };
  // rig::plot's SVG, parsed as an inert document.
  const figure = (name, markup) => {
    const svg = new DOMParser().parseFromString(markup, 'text/html').body.firstElementChild;
    if (!svg) return;
    const el = document.getElementById(name);
    el.replaceChildren(document.importNode(svg, true));
    el.dataset.drawn = String(Number(el.dataset.drawn || 0) + 1);  // redrawn by the script
  };
  const show = (live) => {
    const s = live.session;
    text('state', s.status + (s.status_reason ? ' (' + s.status_reason + ')' : ''));
    text('completed', String(live.completed_steps));
    text('planned', String(live.planned_steps));
    const bar = document.getElementById('bar');
    bar.max = Math.max(1, live.planned_steps);
    bar.value = live.completed_steps;
    text('eta', live.eta_text === null ? '-' : live.eta_text);
    text('elapsed', live.elapsed_text === null ? '-' : live.elapsed_text);
    text('next', live.next ? live.next.phase + ' ' + live.next.label + ' at ' +
                                 live.next.commanded_text + ' deg' : '-');
    const last = live.last_step;
    text('last', last ? last.phase + ' ' + last.label + ' at ' + live.last_commanded_text +
                            ' deg' + (last.unstable ? ' UNSTABLE' : '') : '-');
    text('field', last ? vec(last.mean_nT, 1) : '-');
    text('noise', last ? vec(last.stddev_nT, 2) : '-');
    rows('samples', live.last_samples, (x) => [fmt(x.t_s, 2), ...x.field_nT.map((v) => fmt(v, 1))]);
    rows('events', live.events, (e) => [e.time, e.kind, e.message]);
    figure('coverage', live.coverage_svg);
    figure('drift', live.drift_svg);
    updates += 1;
    root.dataset.updates = String(updates);
    root.dataset.completed = String(live.completed_steps);
  };
  const poll = async () => {
    let running = true;
    try {
      const res = await fetch('/api/sessions/' + id + '/live?after=' + after + '&wait_ms=5000',
                              {cache: 'no-store'});
      if (res.ok) {
        const live = await res.json();
        show(live);
        after = live.stored_steps;
        running = live.session.status === 'running' || live.session.status === 'created';
      }
    } catch (e) {
      // The server went away or the network dropped: try again shortly.
    }
    if (running) setTimeout(poll, 250);
  };
  poll();
})();
)js";

void live_page(const Context& c, const httplib::Request& req, httplib::Response& res) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const int64_t id = id_match(req);
  const app::LiveRun live = app::live_run(store, id);
  const db::SessionRecord& s = live.summary.record;

  Html h;
  h.open("div", {{"id", "live"},
                 {"data-session", std::to_string(id)},
                 {"data-stored", std::to_string(live.summary.steps)},
                 {"data-initial-completed", std::to_string(live.summary.steps_completed)},
                 {"data-completed", std::to_string(live.summary.steps_completed)},
                 {"data-updates", "0"}});
  h.element("h1",
            "Session " + std::to_string(id) + (s.sensor ? ", sensor " + *s.sensor : "") + ", live");
  h.open("p").element("a", "the session's page", {{"href", "/sessions/" + std::to_string(id)}});
  h.close("p");
  h.open("section", {{"id", "progress"}}).element("h2", "Progress");
  h.open("p").text("state ").element(
      "strong",
      std::string(db::to_string(s.status)) + (s.status_reason ? " (" + *s.status_reason + ")" : ""),
      {{"id", "state"}});
  h.close("p").open("p").text("steps ");
  h.element("strong", std::to_string(live.summary.steps_completed), {{"id", "completed"}});
  h.text(" of ").element("span", std::to_string(live.planned_steps), {{"id", "planned"}});
  h.raw(" ").open("progress", {{"id", "bar"},
                               {"max", std::to_string(std::max(1, live.planned_steps))},
                               {"value", std::to_string(live.summary.steps_completed)}});
  h.close("progress").close("p");
  h.open("p").text("ETA ").element("strong", live.eta_s ? app::duration_text(*live.eta_s) : "-",
                                   {{"id", "eta"}});
  h.text(", elapsed ")
      .element("span", live.elapsed_s ? app::duration_text(*live.elapsed_s) : "-",
               {{"id", "elapsed"}});
  h.close("p").close("section");

  h.open("section", {{"id", "attitude"}}).element("h2", "Where the table is");
  h.open("dl");
  h.element("dt", "next")
      .element("dd",
               live.next ? live.next->phase + " " + live.next->label + " at " +
                               app::angles_text(live.next->commanded, live.axes) + " deg"
                         : "-",
               {{"id", "next"}});
  const auto& last = live.last_step;
  h.element("dt", "last stored")
      .element("dd",
               last ? last->phase + " " + last->label + " at " +
                          app::angles_text(last->commanded, live.axes) + " deg" +
                          (last->unstable ? " UNSTABLE" : "")
                    : "-",
               {{"id", "last"}});
  h.element("dt", "its field nT")
      .element("dd", last ? vector_text(last->mean_nT, 1) : "-", {{"id", "field"}});
  h.element("dt", "its noise (sample std) nT")
      .element("dd", last ? vector_text(last->stddev_nT, 2) : "-", {{"id", "noise"}});
  h.close("dl").close("section");

  h.open("section", {{"id", "live-coverage"}}).element("h2", "Coverage so far");
  h.open("figure", {{"id", "coverage"}}).raw(live.coverage_svg).close("figure").close("section");
  // The reference magnetometer's variation so far (issue 28), when the run logs one.
  h.open("section", {{"id", "live-drift"}}).element("h2", "Drift of the lab field so far");
  h.open("figure", {{"id", "drift"}}).raw(live.drift_svg).close("figure").close("section");

  h.open("section", {{"id", "last-samples"}}).element("h2", "The last step's samples");
  h.open("table").open("thead").open("tr");
  for (const char* t : {"t s", "x nT", "y nT", "z nT"}) h.element("th", t);
  h.close("tr").close("thead").open("tbody", {{"id", "samples"}});
  for (const auto& x : live.last_samples)
    h.open("tr")
        .element("td", number(x.t_s, 2))
        .element("td", number(x.field_nT.x(), 1))
        .element("td", number(x.field_nT.y(), 1))
        .element("td", number(x.field_nT.z(), 1))
        .close("tr");
  h.close("tbody").close("table").close("section");

  h.open("section", {{"id", "live-events"}}).element("h2", "Events");
  h.open("table", {{"class", "events"}}).open("thead").open("tr");
  for (const char* t : {"time", "kind", "message"}) h.element("th", t);
  h.close("tr").close("thead").open("tbody", {{"id", "events"}});
  for (const auto& e : live.events)
    h.open("tr").element("td", e.time).element("td", e.kind).element("td", e.message).close("tr");
  h.close("tbody").close("table").close("section");
  h.close("div");
  send_page(res, c, "Session " + std::to_string(id) + " live", h, {"/assets/live.js"});
}

nlohmann::json live_json(const Context& c, const httplib::Request& req) {
  const int64_t id = id_match(req);
  const int64_t after = int_param(req, "after", -1, -1, INT64_MAX);
  const int64_t wait_ms = int_param(req, "wait_ms", 0, 0, kMaxWaitMs);
  const db::Store store = c.open(app::StoreAccess::kRead);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(wait_ms);
  const bool may_wait = after >= 0 && wait_ms > 0 && g_waiting.fetch_add(1) < kMaxWaiting;
  struct Release {
    bool held;
    ~Release() {
      if (held) g_waiting.fetch_sub(1);
    }
  } release{after >= 0 && wait_ms > 0};
  const std::stop_token stopping = c.heavy->server_stopping();  // SIGTERM ends the wait
  while (may_wait && std::chrono::steady_clock::now() < deadline && !stopping.stop_requested()) {
    // A new read of the WAL each time: the run's commits show as they are made.
    const db::SessionRecord s = store.session(id);
    if (s.steps != after || !may_change(s.status)) break;
    std::this_thread::sleep_for(kRecheck);
  }
  return app::live_run_json(app::live_run(store, id));
}

}  // namespace

void add_live_routes(httplib::Server& server, const Context& context) {
  server.Get(R"(/sessions/(\d+)/live)", page_route(context, live_page));
  server.Get("/assets/live.js", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(kLiveScript), "text/javascript; charset=utf-8");
  });
  server.Get(R"(/api/sessions/(\d+)/live)", json_route(context, live_json));
}

}  // namespace rig::web
