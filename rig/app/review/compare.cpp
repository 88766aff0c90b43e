#include "rig/app/review/compare.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "rig/app/common/cancel.h"
#include "rig/app/common/html.h"
#include "rig/plot/bar_chart.h"

namespace rig::app {

namespace {

// Readings between two looks at the stop token.
constexpr std::size_t kReadingsPerCheck = 256;

using nlohmann::json;

bool parse_id(std::string_view text, int64_t* out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return error == std::errc() && end == text.data() + text.size() && *out > 0;
}

std::string decimals_text(std::optional<double> v, int decimals) {
  if (!v || !std::isfinite(*v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, *v);
  return text;
}

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json parameter_json(const std::optional<solver::Parameter>& p) {
  if (!p) return nullptr;
  return {{"value", p->value}, {"std_error", p->std_error}};
}

std::string fit_name(const Report& r) {
  return "session " + std::to_string(r.session.id) + " fit " + std::to_string(r.fit.id) + " (" +
         std::string(solver::to_string(r.fit.result.model)) + ", " +
         std::string(db::to_string(r.fit.status)) + ")";
}

}  // namespace

FitRef parse_fit_ref(const std::string& field, const std::string& text) {
  FitRef ref;
  const auto colon = text.find(':');
  int64_t fit = 0;
  const bool ok =
      parse_id(std::string_view(text).substr(0, colon), &ref.session) &&
      (colon == std::string::npos || parse_id(std::string_view(text).substr(colon + 1), &fit));
  if (!ok) throw std::invalid_argument(field + ": '" + text + "' is not SESSION or SESSION:FIT");
  if (colon != std::string::npos) ref.fit = fit;
  return ref;
}

std::optional<int64_t> preferred_fit(const db::Store& store, int64_t session) {
  if (const auto accepted = store.accepted_fit(session, db::FitReadings::kWithout))
    return accepted->id;
  const auto fits = store.fits(session, db::FitReadings::kWithout);
  if (fits.empty()) return std::nullopt;
  return fits.back().id;
}

std::string model_meaning(solver::Model model) {
  switch (model) {
    case solver::Model::kAffine:
      return "the carrier's effect alone: the reading with the carrier against the same "
             "sensor's reading without it, attitude by attitude";
    case solver::Model::kScalar:
      return "the sensor's and the carrier's errors against the total field only, with no "
             "direction";
    case solver::Model::kAttitude:
      return "the sensor's own errors, the carrier's and the sensor's mounting on the table, "
             "against the lab field turned by the table";
    case solver::Model::kOrthogonality:
      return "the angles between the sensor's axes (the matrix C), from plane scans, with no "
             "correction of the field";
  }
  return "?";
}

FitComparison compare_fits(const db::Store& store, const FitRef& a, const FitRef& b,
                           const std::stop_token& stop) {
  const auto load = [&store](const FitRef& ref) {
    const auto fit = ref.fit ? ref.fit : preferred_fit(store, ref.session);
    if (!fit) throw db::NotFound("session " + std::to_string(ref.session) + " has no fit");
    return load_report(store, ref.session, fit);
  };
  FitComparison c{load(a), load(b), {}, {}, {}};
  if (c.a.session.id != c.b.session.id &&
      (!c.a.session.sensor || !c.b.session.sensor || *c.a.session.sensor != *c.b.session.sensor))
    throw std::invalid_argument(
        "fits of two sessions are compared only for the same sensor: session " +
        std::to_string(c.a.session.id) + " has " + c.a.session.sensor.value_or("no serial") +
        ", session " + std::to_string(c.b.session.id) + " has " +
        c.b.session.sensor.value_or("no serial"));

  for (const auto& p : c.a.fit.result.parameters) c.parameters.push_back({p.name, p, {}, {}, {}});
  for (const auto& p : c.b.fit.result.parameters) {
    auto row = std::find_if(c.parameters.begin(), c.parameters.end(),
                            [&p](const ParameterRow& r) { return r.name == p.name; });
    if (row == c.parameters.end())
      row = c.parameters.insert(c.parameters.end(), {p.name, {}, {}, {}, {}});
    row->b = p;
  }
  const solver::Model model_a = c.a.fit.result.model, model_b = c.b.fit.result.model;
  if (model_a != model_b)
    c.models_differ = "These fits are of two models: A is " +
                      std::string(solver::to_string(model_a)) + ", which describes " +
                      model_meaning(model_a) + "; B is " + std::string(solver::to_string(model_b)) +
                      ", which describes " + model_meaning(model_b) +
                      ". A parameter of one is not the same quantity as the parameter of the "
                      "same name in the other, so their differences are not shown. The after "
                      "errors of the readings are each fit's against its own reference, in nT: "
                      "compare those.";
  for (auto& row : c.parameters) {
    if (!row.a || !row.b || c.models_differ) continue;
    row.difference = row.b->value - row.a->value;
    const double se = std::hypot(row.a->std_error, row.b->std_error);
    if (se > 0) row.sigmas = std::abs(*row.difference) / se;
  }
  for (const auto& r : c.a.fit.result.readings)
    c.readings.push_back({r.label, r.set, r.after_nT, {}});
  const auto& b_readings = c.b.fit.result.readings;
  for (std::size_t i = 0; i < b_readings.size(); ++i) {
    const auto& r = b_readings[i];
    if (i % kReadingsPerCheck == 0) throw_if_cancelled(stop);  // each scans a's readings
    auto row = std::find_if(c.readings.begin(), c.readings.end(),
                            [&r](const ReadingRow& x) { return x.label == r.label; });
    if (row == c.readings.end())
      row = c.readings.insert(c.readings.end(), {r.label, r.set, {}, {}});
    row->b_after_nT = r.after_nT;
  }
  return c;
}

json comparison_json(const FitComparison& c) {
  json parameters = json::array();
  for (const auto& p : c.parameters)
    parameters.push_back({{"name", p.name},
                          {"a", parameter_json(p.a)},
                          {"b", parameter_json(p.b)},
                          {"difference", optional_number(p.difference)},
                          {"sigmas", optional_number(p.sigmas)}});
  json readings = json::array();
  for (const auto& r : c.readings)
    readings.push_back({{"label", r.label},
                        {"set", solver::to_string(r.set)},
                        {"a_after_nT", optional_number(r.a_after_nT)},
                        {"b_after_nT", optional_number(r.b_after_nT)}});
  return {{"a", report_json(c.a)},
          {"b", report_json(c.b)},
          {"models_differ", c.models_differ ? json(*c.models_differ) : json(nullptr)},
          {"parameters", parameters},
          {"readings", readings}};
}

std::string render_comparison_html(const FitComparison& c) {
  Html h;
  if (c.models_differ)
    h.element("p", *c.models_differ, {{"id", "models-differ"}, {"class", "warning"}});
  h.open("section", {{"id", "compare-summary"}}).element("h2", "The two fits");
  h.open("table").open("thead").open("tr");
  for (const char* title : {"", "fit", "sensor", "model", "loss", "n fit", "after RMS fit nT",
                            "after RMS test nT", "after RMS cv nT", "condition"})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& [name, r] : {std::pair{"A", &c.a}, std::pair{"B", &c.b}}) {
    const solver::FitResult& f = r->fit.result;
    h.open("tr").element("th", name).element("td", fit_name(*r));
    h.element("td", r->session.sensor.value_or("-"));
    h.element("td", solver::to_string(f.model)).element("td", solver::to_string(f.loss));
    h.element("td", std::to_string(f.fit_set.after.n), {{"class", "num"}});
    h.element(
        "td",
        decimals_text(f.fit_set.after.n ? std::optional(f.fit_set.after.rms) : std::nullopt, 1),
        {{"class", "num"}});
    h.element("td",
              decimals_text(f.test_set ? std::optional(f.test_set->after.rms) : std::nullopt, 1),
              {{"class", "num"}});
    h.element(
        "td",
        decimals_text(
            f.cross_validation ? std::optional(f.cross_validation->after.rms) : std::nullopt, 1),
        {{"class", "num"}});
    h.element("td", decimals_text(f.condition_number, 1), {{"class", "num"}}).close("tr");
  }
  h.close("tbody").close("table").close("section");

  h.open("section", {{"id", "compare-parameters"}}).element("h2", "Parameters");
  h.element("p",
            c.models_differ ? "Each fit's parameters with their standard errors, side by side "
                              "only: the two models' parameters are not the same quantities."
                            : "Each parameter with its standard error; the difference B - A, and "
                              "how many combined standard errors sqrt(se_A^2 + se_B^2) it is.",
            {{"class", "note"}});
  h.open("table", {{"class", "parameters"}}).open("thead").open("tr");
  std::vector<std::string> titles = {"parameter", "A", "+- se A", "B", "+- se B"};
  if (!c.models_differ) titles.insert(titles.end(), {"B - A", "sigmas"});
  for (const auto& title : titles) h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& p : c.parameters) {
    const auto value = [](const std::optional<solver::Parameter>& x) {
      return x ? std::optional(x->value) : std::nullopt;
    };
    const auto se = [](const std::optional<solver::Parameter>& x) {
      return x ? std::optional(x->std_error) : std::nullopt;
    };
    h.open("tr", {{"data-parameter", p.name}}).element("td", p.name);
    std::vector<std::string> cells = {decimals_text(value(p.a), 5), decimals_text(se(p.a), 5),
                                      decimals_text(value(p.b), 5), decimals_text(se(p.b), 5)};
    if (!c.models_differ)
      cells.insert(cells.end(), {decimals_text(p.difference, 5), decimals_text(p.sigmas, 1)});
    for (const auto& text : cells) h.element("td", text, {{"class", "num"}});
    h.close("tr");
  }
  h.close("tbody").close("table").close("section");

  h.open("section", {{"id", "compare-readings"}}).element("h2", "After error of each reading");
  plot::BarChart chart;
  chart.label = "Total-field error after compensation, per reading, fit A and fit B overlaid";
  chart.y_label = "after error, nT";
  chart.unit = "nT";
  chart.series = {{"A: " + fit_name(c.a), "after", {}}, {"B: " + fit_name(c.b), "cv", {}}};
  for (const auto& r : c.readings) {
    chart.categories.push_back(r.label);
    chart.series[0].values.push_back(r.a_after_nT);
    chart.series[1].values.push_back(r.b_after_nT);
  }
  h.figure(plot::render_bar_chart(chart),
           "|F^| - |F| of each reading under either fit (readings matched by label; fit and test "
           "sets alike). A reading only one fit has shows one bar.");
  h.open("table", {{"class", "readings"}}).open("thead").open("tr");
  for (const char* title : {"reading", "set", "after A nT", "after B nT"}) h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& r : c.readings) {
    h.open("tr", {{"data-reading", r.label}}).element("td", r.label);
    h.element("td", solver::to_string(r.set));
    h.element("td", decimals_text(r.a_after_nT, 1), {{"class", "num"}});
    h.element("td", decimals_text(r.b_after_nT, 1), {{"class", "num"}}).close("tr");
  }
  h.close("tbody").close("table").close("section");
  return std::move(h).str();
}

}  // namespace rig::app
