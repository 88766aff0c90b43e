// The HTML report's sections. What the page needs beyond the report model is read from the
// store first (report_page_data.cpp: steps, events, the field directions, the retries, the
// names and hash of the stored texts); the sections here format what they are given
// (STYLE.md, 14). Markup
// comes from literals here and from rig::plot; every other string goes through Html::text()
// or an attribute value, both escaped (STYLE.md, 13).
#include "rig/app/review/report_html.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>

#include "review/drift_html.h"
#include "review/report_density.h"
#include "review/report_page_data.h"
#include "review/report_readings.h"
#include "review/report_summary.h"
#include "review/thermal_html.h"
#include "review/uncertainty_html.h"
#include "rig/app/common/cancel.h"
#include "rig/app/common/html.h"
#include "rig/app/common/text_escape.h"
#include "rig/app/fit/fit_verdict.h"
#include "rig/app/review/sessions.h"
#include "rig/drivers/profile.h"
#include "rig/plot/bar_chart.h"
#include "rig/plot/scatter.h"
#include "rig/plot/sphere_map.h"
#include "rig/plot/svg.h"
#include "rig/plot/timeline.h"
#include "rig/procedures/procedure.h"

namespace rig::app {
namespace {

using internal::kMaxMarks;
using internal::kTableRows;
using internal::NumberedReading;
using internal::PageData;
using internal::read_page_data;
using internal::ReportReadings;

using solver::FitResult;
using solver::Mat3;
using solver::ReadingSet;
using solver::Vec3;

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  std::string s = text;
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);
  return s;
}

struct Column {
  std::string title;
  bool numeric = false;
};

void table(Html& h, const std::vector<Column>& columns,
           const std::vector<std::vector<std::string>>& rows, std::string_view css_class = {}) {
  h.open("table", {{"class", css_class}}).open("thead").open("tr");
  for (const auto& c : columns) h.element("th", c.title, {{"class", c.numeric ? "num" : ""}});
  h.close("tr").close("thead").open("tbody");
  for (const auto& row : rows) {
    h.open("tr");
    for (std::size_t i = 0; i < row.size(); ++i)
      h.element("td", row[i], {{"class", i < columns.size() && columns[i].numeric ? "num" : ""}});
    h.close("tr");
  }
  h.close("tbody").close("table");
}

void matrix(Html& h, std::string_view name, const Mat3& m, int decimals) {
  h.open("div", {{"class", "matrix"}})
      .element("span", std::string(name) + " =", {{"class", "name"}});
  h.open("table", {{"class", "matrix"}});
  for (int r = 0; r < 3; ++r) {
    h.open("tr");
    for (int c = 0; c < 3; ++c) h.element("td", fixed(m(r, c), decimals), {{"class", "num"}});
    h.close("tr");
  }
  h.close("table").close("div");
}

void vector3(Html& h, std::string_view name, const Vec3& v, int decimals, std::string_view unit) {
  h.open("div", {{"class", "matrix"}})
      .element("span", std::string(name) + " =", {{"class", "name"}});
  h.open("table", {{"class", "matrix"}});
  for (int r = 0; r < 3; ++r)
    h.open("tr").element("td", fixed(v(r), decimals), {{"class", "num"}}).close("tr");
  h.close("table").element("span", unit, {{"class", "unit"}}).close("div");
}

// ---------------------------------------------------------------------------------------------
// Sections.

std::string set_name(ReadingSet set) { return std::string(solver::to_string(set)); }

void section_verdict(Html& h, const Report& report, const std::optional<ReportVerdict>& given) {
  const FitResult& r = report.fit.result;
  const db::FitRecord& fit = report.fit;
  // The stored standing of the fit unless the caller gives another (e.g. a preview's).
  const FitStanding standing = fit_standing(fit);
  const ReportVerdict verdict =
      given.value_or(ReportVerdict{std::string(to_string(standing)), fit.reasons});
  h.open("section", {{"id", "verdict"}}).element("h2", "Verdict");
  const std::string& status = verdict.status;
  const bool known = status == "accepted" || status == "rejected" || status == "candidate";
  const std::string css = given ? (known ? "status-" + status : "") : standing_class(standing);
  h.open("p", {{"class", "verdict"}})
      .element("span", status, {{"class", css.empty() ? "status" : "status " + css}})
      .close("p");
  if (!given && fit.id != 0)
    h.element("p", "Standing: " + standing_text(fit) + ".", {{"class", "standing"}});
  if (!given && report.newer_candidate)
    h.element("p",
              "Newer candidate: " + fit_brief_text(*report.newer_candidate) +
                  " (this report shows the session's accepted fit).",
              {{"class", "newer-candidate " + standing_class(report.newer_candidate->standing)}});
  if (!given && fit.id == 0)
    h.element("p", "A preview: this fit is not stored.", {{"class", "note"}});
  if (!verdict.reasons.empty()) {
    h.open("ul", {{"class", "reasons"}});
    for (const auto& reason : verdict.reasons) h.element("li", reason);
    h.close("ul");
  }
  for (const auto& w : verdict_warnings(r)) h.element("p", "Warning: " + w, {{"class", "warning"}});
  std::vector<std::vector<std::string>> rows;
  const auto row = [&](const std::string& set, const solver::SetSummary& s) {
    rows.push_back({set, std::to_string(s.after.n), fixed(s.before.rms, 1), fixed(s.after.rms, 1),
                    fixed(s.after.max_abs, 1)});
  };
  if (r.fit_set.after.n) row("fit", r.fit_set);
  if (r.test_set) row("test", *r.test_set);
  if (r.cross_validation) row(r.cross_validation_method, *r.cross_validation);
  if (!rows.empty())
    table(h,
          {{"set"},
           {"n", true},
           {"rms before, nT", true},
           {"rms after, nT", true},
           {"max |e| after, nT", true}},
          rows, "key-figures");
  if (!r.outliers.empty()) {
    std::string list;
    for (std::size_t i = 0; i < std::min(r.outliers.size(), kTableRows); ++i)
      list += (list.empty() ? "" : ", ") + r.outliers[i];
    if (r.outliers.size() > kTableRows)
      list += " and " + std::to_string(r.outliers.size() - kTableRows) + " more (" +
              std::to_string(r.outliers.size()) + " in all; the per-reading table flags them)";
    h.element("p", "Outliers: " + list, {{"class", "warning"}});
  }
  for (const auto& w : r.warnings) h.element("p", "Warning: " + w, {{"class", "warning"}});
  h.close("section");
}

plot::BarChart error_chart(const FitResult& r, ReadingSet set, bool with_cv) {
  plot::BarChart chart;
  chart.label = "Total-field error per reading, " + set_name(set) + " set";
  chart.y_label = "error, nT";
  chart.unit = "nT";
  chart.series = {{"before", "before", {}}, {"after", "after", {}}};
  if (with_cv)
    chart.series.push_back({"after, left out (" + r.cross_validation_method + ")", "cv", {}});
  for (const auto& x : r.readings) {
    if (x.set != set) continue;
    chart.categories.push_back(x.label);
    chart.series[0].values.push_back(x.before_nT);
    chart.series[1].values.push_back(x.after_nT);
    if (with_cv) chart.series[2].values.push_back(x.cv_after_nT);
  }
  return chart;
}

// Every reading's after error on a scale of its own: beside the before errors, the after bars
// are often a few pixels high.
plot::BarChart after_chart(const FitResult& r, bool with_cv) {
  plot::BarChart chart;
  chart.label = "Total-field error after compensation per reading, on its own scale";
  chart.y_label = "error, nT";
  chart.unit = "nT";
  chart.height = 220;
  chart.series = {{"after", "after", {}}};
  if (with_cv)
    chart.series.push_back({"after, left out (" + r.cross_validation_method + ")", "cv", {}});
  for (const auto& x : r.readings) {
    chart.categories.push_back(x.label);
    chart.series[0].values.push_back(x.after_nT);
    if (with_cv) chart.series[1].values.push_back(x.cv_after_nT);
  }
  return chart;
}

// Past kMaxMarks readings: the before and after errors of each set as densities.
void error_densities(Html& h, const ReportReadings& rr, bool test) {
  const std::string how = " per reading, as a density (" + std::to_string(rr.n) +
                          " readings: a cell's shade says how many fall in it); the " +
                          std::to_string(internal::kWorstDrawn) +
                          " worst by |after| drawn as points and named.";
  h.figure(plot::render_density(rr.fit_before),
           "Fit set: before compensation, |Fm| \xE2\x88\x92 |F|" + how);
  h.figure(plot::render_density(rr.fit_after),
           "Fit set: after compensation, |F^| \xE2\x88\x92 |F|" + how);
  if (test)
    h.figure(plot::render_density(rr.test_after),
             "Test set (readings not used by the fit): after compensation" + how);
  else
    h.element("p", "No test readings: the session holds none out.", {{"class", "note"}});
}

std::vector<std::string> reading_row(const solver::ReadingResult& x) {
  return {x.label,
          set_name(x.set),
          fixed(x.before_nT, 1),
          fixed(x.after_nT, 1),
          x.cv_after_nT ? fixed(*x.cv_after_nT, 1) : "-",
          x.vector_residual_nT ? fixed(x.vector_residual_nT->norm(), 1) : "-",
          x.outlier ? "outlier" : ""};
}

const std::vector<Column>& reading_columns() {
  static const std::vector<Column> columns = {{"#", true},
                                              {"label"},
                                              {"set"},
                                              {"before", true},
                                              {"after", true},
                                              {"left out", true},
                                              {"|F^ \xE2\x88\x92 F|", true},
                                              {""}};
  return columns;
}

void reading_table(Html& h, const std::vector<NumberedReading>& which, std::string_view css_class) {
  std::vector<std::vector<std::string>> rows;
  rows.reserve(which.size());
  for (const auto& x : which) {
    rows.push_back(reading_row(x.reading));
    rows.back().insert(rows.back().begin(), std::to_string(x.index + 1));
  }
  table(h, reading_columns(), rows, css_class);
}

// The way to the other readings: links on a page that has them, else the command line.
void reading_pager(Html& h, const Report& report, const ReadingPage& page, std::size_t first,
                   std::size_t end, std::size_t n) {
  const auto limit = static_cast<std::size_t>(std::max<int64_t>(1, page.limit));
  if (page.link.empty()) {
    const std::string fit = report.fit.id ? " --fit " + std::to_string(report.fit.id) : "";
    h.element("p",
              "The other " + std::to_string(n - (end - first)) + " readings: rig report " +
                  std::to_string(report.session.id) + fit + " --format html --offset " +
                  std::to_string(end < n ? end : 0) + " --limit " + std::to_string(limit) +
                  " (or as text, rig report " + std::to_string(report.session.id) + fit +
                  " --offset N --limit M).",
              {{"class", "note pager"}});
    return;
  }
  const auto href = [&](std::size_t offset) {
    return page.link + "reading_offset=" + std::to_string(offset) +
           "&reading_limit=" + std::to_string(limit) + "#errors";
  };
  h.open("p", {{"class", "pager readings-pager"}});
  if (first > 0) h.element("a", "previous", {{"href", href(first > limit ? first - limit : 0)}});
  if (first > 0 && end < n) h.raw(" ");
  if (end < n) h.element("a", "next", {{"href", href(end)}});
  h.close("p");
}

// Every reading's row for a few of them; for more, the worst and one page, with the way on.
void reading_tables(Html& h, const Report& report, const ReadingPage& page,
                    const ReportReadings& rr) {
  const std::size_t n = rr.n;
  const std::size_t first =
      std::min(n, static_cast<std::size_t>(std::max<int64_t>(0, page.offset)));
  const std::size_t end = first + rr.page.size();
  if (first == 0 && end == n) {
    h.open("details").element("summary", "Per reading, nT");
    reading_table(h, rr.page, "readings");
    h.close("details");
    return;
  }
  // Opened when a page was asked for: the reader followed a link to it.
  h.open("details", {{"open", page.offset > 0 ? "open" : ""}});
  h.element("summary", "Per reading, nT: the " + std::to_string(std::min(n, kTableRows)) +
                           " worst and readings " + std::to_string(first + 1) + " to " +
                           std::to_string(end) + " of " + std::to_string(n));
  h.element("h3", "The worst by |after|");
  reading_table(h, rr.worst, "worst-readings");
  h.element("h3", "Readings " + std::to_string(first + 1) + " to " + std::to_string(end) + " of " +
                      std::to_string(n) + ", in the fit's order");
  reading_table(h, rr.page, "readings");
  reading_pager(h, report, page, first, end, n);
  h.close("details");
}

void error_charts(Html& h, const FitResult& r, bool cv, bool test) {
  h.figure(plot::render_bar_chart(error_chart(r, ReadingSet::kFit, cv)),
           "Fit set: before |Fm| \xE2\x88\x92 |F|, after |F^| \xE2\x88\x92 |F|" +
               std::string(cv ? ", and after with the reading left out of the fit (" +
                                    r.cross_validation_method + ")"
                              : "") +
               ".");
  if (test)
    h.figure(plot::render_bar_chart(error_chart(r, ReadingSet::kTest, false)),
             "Test set: readings not used by the fit.");
  else
    h.element("p", "No test readings: the session holds none out.", {{"class", "note"}});
  h.figure(plot::render_bar_chart(after_chart(r, cv)),
           std::string("After compensation only, on its own scale: the fit readings") +
               (test ? ", then the test readings." : "."));
}

void summary_table(Html& h, const FitResult& r) {
  std::vector<std::vector<std::string>> rows;
  const auto add = [&](const std::string& set, const solver::SetSummary& s) {
    for (const auto* e : {&s.before, &s.after})
      rows.push_back({set, e == &s.before ? "before" : "after", std::to_string(e->n),
                      fixed(e->min, 1), fixed(e->max, 1), fixed(e->mean, 1), fixed(e->rms, 1),
                      fixed(e->max_abs, 1)});
  };
  add("fit", r.fit_set);
  if (r.test_set) add("test", *r.test_set);
  if (r.cross_validation) add(r.cross_validation_method, *r.cross_validation);
  table(h,
        {{"set"},
         {""},
         {"n", true},
         {"min", true},
         {"max", true},
         {"mean", true},
         {"rms", true},
         {"max |e|", true}},
        rows);
}

// `r` holds every reading when they are few enough to draw one by one (rr.all).
void section_errors(Html& h, const Report& report, const FitResult& r, const ReportReadings& rr,
                    const ReadingPage& page) {
  h.open("section", {{"id", "errors"}}).element("h2", "Total-field error, before and after");
  if (rr.n == 0) {
    h.element("p", "This fit has no per-reading errors.", {{"class", "note"}}).close("section");
    return;
  }
  if (rr.n > kMaxMarks) {
    error_densities(h, rr, rr.test);
  } else {
    error_charts(h, r, rr.cv, rr.test);
  }
  summary_table(h, r);
  reading_tables(h, report, page, rr);
  h.close("section");
}

void section_residuals(Html& h, const FitResult& r, const ReportReadings& rr) {
  h.open("section", {{"id", "residuals"}}).element("h2", "Residuals per axis");
  plot::ScatterChart chart;
  chart.label = "Vector residual F^ \xE2\x88\x92 F per axis and reading";
  chart.y_label = "residual, nT";
  const char* axes[] = {"x", "y", "z"};
  const plot::Marker markers[] = {plot::Marker::kCircle, plot::Marker::kSquare,
                                  plot::Marker::kTriangle};
  for (int a = 0; a < 3; ++a)
    chart.series.push_back({axes[a], std::string("axis-") + axes[a], markers[a], {}, {}});
  // Past kMaxMarks readings a density (which needs only to know there are residuals).
  const bool dense = rr.n > kMaxMarks;
  if (dense && rr.residuals) chart.series[0].points.push_back({0, 0});
  for (std::size_t i = 0; i < (dense ? 0 : r.readings.size()); ++i) {
    const auto& x = r.readings[i];
    chart.x_categories.push_back(x.label);
    if (!x.vector_residual_nT) continue;
    for (int a = 0; a < 3; ++a) {
      const double v = (*x.vector_residual_nT)(a);
      chart.series[static_cast<std::size_t>(a)].points.push_back(
          {static_cast<double>(i) + 0.22 * (a - 1), v});
      chart.series[static_cast<std::size_t>(a)].tooltips.push_back(
          x.label + " (" + set_name(x.set) + "), " + axes[a] + ": " + fixed(v, 1) + " nT");
    }
  }
  if (chart.series[0].points.empty())
    h.element("p",
              "No vector residuals: the references are totals only (or the fit has no readings).",
              {{"class", "note"}});
  else if (dense)
    h.figure(plot::render_density(rr.residual),
             "Residual of the corrected field against the reference, F^ \xE2\x88\x92 F, the "
             "sensor axes x, y and z pooled, as a density against the reading's number in the "
             "fit's order; the " +
                 std::to_string(internal::kWorstDrawn) +
                 " worst by |after| drawn as points at their largest component.");
  else
    h.figure(plot::render_scatter(chart),
             "Residual of the corrected field against the reference, F^ \xE2\x88\x92 F, sensor "
             "axes x, y, z; fit and test readings in the fit's order.");
  h.close("section");
}

void section_coverage(Html& h, const FitResult& r, const ReportReadings& rr) {
  h.open("section", {{"id", "coverage"}}).element("h2", "Coverage of the sphere");
  if (rr.n > kMaxMarks) {
    if (rr.directions)
      h.figure(plot::render_sphere_density(rr.coverage),
               "Direction of the measured field Fm in the sensor frame at each of the " +
                   std::to_string(rr.n) +
                   " readings, as a density (a cell's shade says how many fall in it), "
                   "Lambert azimuthal equal-area, one disc per hemisphere seen from outside; the " +
                   std::to_string(internal::kWorstDrawn) + " worst by |after| drawn as points." +
                   (r.sphere_coverage ? " The fit's sphere coverage (share of the 20 icosahedron "
                                        "faces hit): " +
                                            fixed(100 * *r.sphere_coverage, 0) + "%."
                                      : std::string()));
    else
      h.element("p", "No measured field directions for this fit's readings.", {{"class", "note"}});
    h.close("section");
    return;
  }
  plot::SphereMap map;
  map.label = "Field directions in the sensor frame, Lambert azimuthal equal-area";
  map.series = {{"fit", "set-fit", {}, {}}, {"test", "set-test", {}, {}}};
  for (std::size_t i = 0; i < r.readings.size(); ++i) {
    if (!rr.all_directions[i]) continue;
    const Vec3& f = *rr.all_directions[i];
    auto& series = map.series[r.readings[i].set == ReadingSet::kFit ? 0 : 1];
    series.directions.push_back({f.x(), f.y(), f.z()});
    series.tooltips.push_back(r.readings[i].label + ": [" + fixed(f.x(), 0) + ", " +
                              fixed(f.y(), 0) + ", " + fixed(f.z(), 0) + "] nT");
  }
  if (map.series[1].directions.empty()) map.series.pop_back();
  if (map.series.front().directions.empty() && map.series.size() == 1) {
    h.element("p", "No measured field directions for this fit's readings.", {{"class", "note"}});
  } else {
    std::string caption =
        "Direction of the measured field Fm (the carrier phase's average) in the sensor frame "
        "at each reading. Lambert azimuthal equal-area projection, one disc per hemisphere, "
        "each seen from outside the sphere; equal areas on the sphere are equal areas on the "
        "map. Circles: 30\xC2\xB0 and 60\xC2\xB0 from each pole.";
    if (r.sphere_coverage)
      caption += " The fit's sphere coverage (share of the 20 icosahedron faces hit): " +
                 fixed(100 * *r.sphere_coverage, 0) + "%.";
    h.figure(plot::render_sphere_map(map), caption);
  }
  h.close("section");
}

void section_parameters(Html& h, const Report& report) {
  const FitResult& r = report.fit.result;
  const bool angles = r.model == solver::Model::kOrthogonality;
  h.open("section", {{"id", "parameters"}}).element("h2", "Parameters");
  h.element(
      "p",
      "Model " + std::string(solver::to_string(r.model)) + ", loss " +
          std::string(solver::to_string(r.loss)) +
          (r.loss == solver::Loss::kL2 ? "" : " (scale " + fixed(r.loss_scale_nT, 1) + " nT)") +
          ". Correction F^ = M (Fm \xE2\x88\x92 b)" +
          (r.model == solver::Model::kScalar ? "." : ", M = A\xE2\x81\xBB\xC2\xB9."));
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : r.parameters) {
    const bool field = !angles && !p.name.empty() && p.name[0] == 'b';  // nT; else unitless
    rows.push_back({p.name, fixed(p.value, field ? 2 : 6), fixed(p.std_error, field ? 2 : 6),
                    angles  ? "deg"
                    : field ? "nT"
                            : ""});
  }
  table(h, {{"name"}, {"value", true}, {"std error", true}, {"unit"}}, rows, "parameters");
  if (!angles) {
    h.open("div", {{"class", "matrices"}});
    if (r.model != solver::Model::kScalar) matrix(h, "A", r.A, 5);
    matrix(h, "M", r.M, 6);
    vector3(h, "b", r.b, 2, "nT");
    h.close("div");
  }
  if (r.decomposition) {
    const auto& d = *r.decomposition;
    h.element("h3", "Decomposition A = K C, b = (K + I) Fc (paper eq. 15)");
    if (!d.orthogonality_given)
      h.element("p", "C = I: the sensor's axes taken as orthogonal.", {{"class", "note"}});
    else if (!report.fit.options.orthogonality_source.empty())
      h.element("p", "C from " + report.fit.options.orthogonality_source + ".");
    h.open("div", {{"class", "matrices"}});
    if (d.orthogonality_given) matrix(h, "C", d.C, 6);
    matrix(h, "K", d.K, 5);
    vector3(h, "Fc", d.Fc, 2, "nT");
    h.close("div");
  }
  if (r.orthogonality) {
    h.element("h3",
              "Sensor non-orthogonality from plane scans (paper eqs. 1\xE2\x80\x93"
              "4)");
    h.open("div", {{"class", "matrices"}});
    matrix(h, "C", r.orthogonality->C, 8);
    h.close("div");
  }
  if (r.composition) {
    const auto& c = *r.composition;
    h.element("h3", "Composed correction: the sensor's own calibration (" + c.sensor_source +
                        ") after the carrier compensation");
    h.element("p",
              "F^ = M (Fm \xE2\x88\x92 b), M = M_s M_c, b = b_c + M_c\xE2\x81\xBB\xC2\xB9 b_s");
    h.open("div", {{"class", "matrices"}});
    matrix(h, "M_s", c.sensor_M, 6);
    vector3(h, "b_s", c.sensor_b, 2, "nT");
    matrix(h, "M", c.M, 6);
    vector3(h, "b", c.b, 2, "nT");
    h.close("div");
    rows.clear();
    for (const auto& stage : c.stages)
      for (const auto& [set, e] : {std::pair{"fit", &stage.fit}, std::pair{"test", &stage.test}})
        if (e->n)
          rows.push_back({stage.name, set, std::to_string(e->n), fixed(e->mean, 1),
                          fixed(e->rms, 1), fixed(e->max_abs, 1)});
    table(h,
          {{"stage"},
           {"set"},
           {"n", true},
           {"mean, nT", true},
           {"rms, nT", true},
           {"max |e|, nT", true}},
          rows);
  }
  const auto* field = r.attitude ? &r.attitude->lab_field : nullptr;
  if (!field && r.lab_field_estimate) field = &r.lab_field_estimate->lab_field;
  if (field)
    h.element("p", "Lab field (table frame) [" + fixed(field->field_nT.x(), 1) + ", " +
                       fixed(field->field_nT.y(), 1) + ", " + fixed(field->field_nT.z(), 1) +
                       "] nT, |B| " + fixed(field->field_nT.norm(), 1) + " nT, from " +
                       field->source + ".");
  if (r.attitude)
    h.element("p", "Kinematic chain " + r.attitude->chain + "; sensor frame turned " +
                       fixed(r.attitude->frame.angle_deg, 3) + "\xC2\xB0 from the table's.");
  const auto& s = r.summary;
  h.element("p",
            "Condition number " + fixed(r.condition_number, 1) + ". Solver " + s.algorithm +
                (angles ? ""
                        : ", " + s.end_state + " (NLopt " + s.termination + "), " +
                              std::to_string(s.iterations) + " evaluations") +
                ", " + fixed(1e3 * s.seconds, 1) + " ms.",
            {{"class", "note"}});
  h.close("section");
}

void section_timeline(Html& h, const PageData& data) {
  h.open("section", {{"id", "timeline"}}).element("h2", "Run timeline");
  int retries = 0, unstable = 0;
  plot::TimelineChart chart;
  chart.label = "Steps and events over the run";
  chart.marks_row = "events";
  std::map<std::string, std::size_t> rows;
  std::vector<std::vector<std::string>> table_rows;
  // A long session's steps and events: the first kTableRows of each listed, the rest named.
  const std::size_t listed_steps = data.step_count > 2 * kTableRows ? kTableRows : data.step_count;
  for (const auto& v : data.step_views) {
    const db::StepRecord& s = data.steps[v.step];
    const int step_retries = std::max(0, v.failed_attempts - (s.unstable ? 1 : 0));
    retries += step_retries;
    unstable += s.unstable;
    if (v.start_s && v.end_s) {
      const auto [it, added] = rows.try_emplace(s.phase, chart.rows.size());
      if (added) chart.rows.push_back(s.phase);
      chart.spans.push_back(
          {it->second, *v.start_s, *v.end_s,
           s.unstable     ? "span-unstable"
           : step_retries ? "span-retried"
                          : "span-ok",
           s.phase + " " + s.label + ": " + fixed(*v.end_s - *v.start_s, 1) + " s" +
               (step_retries ? ", " + counted(step_retries, "retry", "retries") : "") +
               (s.unstable ? ", stored unstable" : "")});
    }
    if (data.positions[v.step] < listed_steps)
      table_rows.push_back(
          {std::to_string(s.index), s.phase, s.label, set_name(s.set), s.started.value_or("-"),
           s.finished.value_or("-"), v.start_s && v.end_s ? fixed(*v.end_s - *v.start_s, 2) : "-",
           std::to_string(s.sample_count), std::to_string(step_retries),
           std::string(db::to_string(s.status)) + (s.unstable ? ", unstable" : "")});
  }
  for (std::size_t i = 0; i < data.events.size(); ++i)
    if (data.event_s[i] && !chart.spans.empty())
      chart.marks.push_back({*data.event_s[i],
                             data.events[i].kind == "unstable" ? "event-unstable" : "event",
                             data.events[i].kind + ": " + data.events[i].message});
  h.element("p", counted(static_cast<long long>(data.step_count), "step") + ", " +
                     counted(retries, "retry", "retries") + ", " + std::to_string(unstable) +
                     " stored unstable (left out of fits), " +
                     counted(static_cast<long long>(data.events.size()), "event") + ".");
  if (chart.spans.empty())
    h.element("p", "No step times recorded (an imported session has none): no timeline.",
              {{"class", "note"}});
  else
    h.figure(plot::render_timeline(chart),
             "Each step from its start to its stored readings, by phase (amber: retried, red: "
             "stored unstable); events below (red: an unstable sampling attempt).");
  if (!table_rows.empty()) {
    h.open("details").element("summary", "Steps");
    table(h,
          {{"#", true},
           {"phase"},
           {"label"},
           {"set"},
           {"started"},
           {"finished"},
           {"duration, s", true},
           {"samples", true},
           {"retries", true},
           {"status"}},
          table_rows, "steps");
    if (listed_steps < data.step_count)
      h.element("p",
                "The first " + std::to_string(listed_steps) + " of " +
                    std::to_string(data.step_count) + " steps; the others with rig show " +
                    std::to_string(data.session_id) +
                    " --offset N --limit M, or the session page's steps.",
                {{"class", "note"}});
    h.close("details");
  }
  table_rows.clear();
  const std::size_t listed_events =
      data.events.size() > 2 * kTableRows ? kTableRows : data.events.size();
  for (std::size_t i = 0; i < listed_events; ++i)
    table_rows.push_back({data.events[i].time, data.events[i].kind, data.events[i].message});
  if (!table_rows.empty()) {
    h.element("h3", "Events");
    table(h, {{"time"}, {"kind"}, {"message"}}, table_rows, "events");
    if (listed_events < data.events.size())
      h.element("p",
                "The first " + std::to_string(listed_events) + " of " +
                    std::to_string(data.events.size()) + " events.",
                {{"class", "note"}});
  }
  h.close("section");
}

void definition(Html& h, std::string_view term, const std::optional<std::string>& value) {
  h.element("dt", term).element("dd", value && !value->empty() ? *value : "-");
}

void section_provenance(Html& h, const Report& report, const PageData& data,
                        const std::string& software_version) {
  const db::SessionRecord& s = report.session;
  const db::FitRecord& f = report.fit;
  h.open("section", {{"id", "provenance"}}).element("h2", "Provenance").open("dl");
  definition(h, "Session",
             std::to_string(s.id) + " (" + s.source + "), " + std::string(db::to_string(s.status)) +
                 (s.status_reason ? ": " + *s.status_reason : ""));
  definition(h, "Created, updated", s.created + ", " + s.updated);
  definition(h, "Fit", f.id ? std::to_string(f.id) + ", " + f.created : "not stored (a preview)");
  definition(h, "Sensor", s.sensor);
  definition(h, "Operator", s.operator_name);
  definition(h, "Host", s.host);
  definition(h, "Notes", s.notes);
  if (s.source_file)
    definition(h, s.source == "import" ? "Imported from" : "Procedure file", *s.source_file);
  if (s.source_sha256) definition(h, "Its SHA-256", *s.source_sha256);
  definition(h, "Rig profile", s.rig_profile ? data.profile_name : "none stored (an import)");
  if (s.rig_profile) definition(h, "Its SHA-256", data.profile_sha256);
  definition(h, "Procedure", s.procedure ? data.procedure_name : "none stored (an import)");
  definition(h, "Recorded with", "rig " + s.tool_version);
  definition(h, "Rendered with", "rig " + software_version);
  h.close("dl");
  if (s.rig_profile)
    h.open("details")
        .element("summary", "Rig profile as run")
        .element("pre", *s.rig_profile)
        .close("details");
  if (s.procedure)
    h.open("details")
        .element("summary", "Procedure as run")
        .element("pre", *s.procedure)
        .close("details");
  h.close("section");
}

constexpr std::string_view kPageCss = R"css(
@page { size: A4; margin: 14mm 12mm; }
html { font: 10pt/1.4 system-ui, "DejaVu Sans", Arial, sans-serif; color: #111; background: #fff; }
body { max-width: 980px; margin: 0 auto; padding: 6mm 4mm; }
h1 { font-size: 17pt; margin: 0 0 2pt; } h2 { font-size: 13pt; margin: 0 0 4pt; border-bottom: 1px solid #bbb; }
h3 { font-size: 11pt; margin: 8pt 0 3pt; }
section { margin: 0 0 12pt; } figure { margin: 4pt 0 8pt; break-inside: avoid; }
figcaption { font-size: 8.5pt; color: #444; }
table { border-collapse: collapse; font-size: 9pt; margin: 4pt 0; break-inside: auto; }
th, td { padding: 1.5pt 5pt; border-bottom: 1px solid #e3e3e3; text-align: left; vertical-align: top; }
th { border-bottom: 1px solid #999; } .num { text-align: right; font-variant-numeric: tabular-nums; }
table.events td:nth-child(3) { word-break: break-word; }
.matrices { display: flex; flex-wrap: wrap; gap: 6pt 18pt; margin: 4pt 0; }
div.matrix { display: flex; align-items: center; gap: 4pt; }
table.matrix { border-left: 1.5px solid #333; border-right: 1.5px solid #333; margin: 0; }
table.matrix td { border: none; padding: 0 4pt; }
.verdict .status { display: inline-block; padding: 2pt 10pt; border-radius: 3pt; font-weight: 700; font-size: 12pt; background: #eee; border: 1px solid #999; }
.status-accepted { background: #dff3df !important; border-color: #2e7d32 !important; color: #1b5e20; }
.status-rejected { background: #fbe0e0 !important; border-color: #c62828 !important; color: #8e1b1b; }
.status-candidate { background: #fff4d6 !important; border-color: #b7791f !important; color: #7a4f0e; }
.status-overridden { background: #ffe0b2 !important; border-color: #e65100 !important; color: #8a3300; font-weight: 700; }
.note { color: #555; font-style: italic; } .warning { color: #8e1b1b; }
dl { display: grid; grid-template-columns: max-content 1fr; gap: 1pt 10pt; font-size: 9pt; }
dt { font-weight: 600; } dd { margin: 0; word-break: break-all; }
pre { font-size: 7.5pt; background: #f6f6f6; padding: 4pt; white-space: pre-wrap; }
svg .before { fill: #b0b0b0; stroke: #6d6d6d; } svg .after { fill: #1f77b4; stroke: #12476d; }
svg .cv { fill: #ff9f43; stroke: #a35208; }
svg .axis-x { fill: #d62728; stroke: #861819; } svg .axis-y { fill: #2ca02c; stroke: #1b631b; }
svg .axis-z { fill: #1f77b4; stroke: #12476d; }
svg .set-fit { fill: #1f77b4; stroke: #0b2f4a; } svg .set-test { fill: #ff7f0e; stroke: #7a3d06; }
svg .span-ok { fill: #6baed6; stroke: #2b6d96; } svg .span-retried { fill: #f0b429; stroke: #8a6100; }
svg .span-unstable { fill: #d62728; stroke: #861819; }
svg .event { fill: #999; stroke: #555; } svg .event-unstable { fill: #d62728; stroke: #861819; }
* { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
@media print { body { max-width: none; padding: 0; } details { display: none; } }
)css";

}  // namespace

std::string report_html_css() { return std::string(plot::plot_css()) + std::string(kPageCss); }

std::string render_report_sections(const Report& report, const db::Store& store,
                                   const std::optional<ReportVerdict>& verdict,
                                   const std::string& software_version, const ReadingPage& page,
                                   const std::stop_token& stop) {
  // From the fit's summary when it has one (a fit stored since schema v13), else from its
  // readings: the same page.
  std::optional<ReportReadings> summarized =
      internal::summarized_readings(report, store, page, stop);
  const PageData data = read_page_data(report, store, stop, !summarized);
  const ReportReadings rr = summarized ? std::move(*summarized)
                                       : internal::read_report_readings(
                                             report, store, page,
                                             [&data](const auto& reading, const auto* pair) {
                                               return data.direction_of(reading, pair);
                                             },
                                             stop);
  // The fit's model, with every reading when they are few enough to draw one by one (read
  // from the store when the report left them there).
  std::optional<FitResult> drawn;
  if (report.readings_in_store) {
    drawn = report.fit.result;
    drawn->readings = rr.all;
  }
  const FitResult& r = drawn ? *drawn : report.fit.result;
  Html h;
  section_verdict(h, report, verdict);
  section_errors(h, report, r, rr, page);
  throw_if_cancelled(stop);
  section_residuals(h, r, rr);
  throw_if_cancelled(stop);
  section_coverage(h, r, rr);
  throw_if_cancelled(stop);
  section_parameters(h, report);
  if (report.uncertainty) internal::section_uncertainty(h, *report.uncertainty);
  internal::section_thermal(h, r);
  internal::section_drift(h, report, store);
  section_timeline(h, data);
  throw_if_cancelled(stop);
  section_provenance(h, report, data, software_version);
  return std::move(h).str();
}

std::string render_report_html(const Report& report, const db::Store& store,
                               const std::optional<ReportVerdict>& verdict,
                               const std::string& software_version, const ReadingPage& page) {
  const db::SessionRecord& s = report.session;
  const std::string title =
      "rig report: session " + std::to_string(s.id) + ", fit " + std::to_string(report.fit.id);
  Html h;
  h.raw("<!DOCTYPE html>\n").open("html", {{"lang", "en"}}).open("head");
  h.raw("<meta charset=\"utf-8\">");
  // Nothing on the page may load or run anything, even if a value slipped past the escaping.
  h.raw(
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "style-src 'unsafe-inline'\">");
  h.raw("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">");
  h.open("meta", {{"name", "generator"}, {"content", "rig " + software_version}});
  h.element("title", title);
  h.open("style").raw(report_html_css()).close("style");
  h.close("head").open("body").open("header").element("h1", "Calibration report");
  h.element("p",
            "Session " + std::to_string(s.id) + ", fit " + std::to_string(report.fit.id) +
                (s.sensor ? ", sensor " + *s.sensor : "") + ", model " +
                std::string(solver::to_string(report.fit.result.model)) + ", " + report.fit.created,
            {{"class", "subtitle"}});
  h.close("header").open("main");
  h.raw(render_report_sections(report, store, verdict, software_version, page));
  h.close("main").close("body").close("html").raw("\n");
  return std::move(h).str();
}

std::string standing_class(FitStanding standing) {
  switch (standing) {
    case FitStanding::kAccepted:
      return "status-accepted";
    case FitStanding::kGatesOverridden:
      return "status-overridden";  // a warning colour: accepted, but not good
    case FitStanding::kRejected:
      return "status-rejected";
    case FitStanding::kCandidate:
      return "status-candidate";
  }
  return "status";
}

}  // namespace rig::app
