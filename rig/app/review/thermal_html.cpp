#include "review/thermal_html.h"

#include <array>
#include <cstdio>
#include <string>

#include "rig/app/review/thermal_report.h"
#include "rig/plot/scatter.h"

namespace rig::app::internal {
namespace {

std::string number(double v, int decimals) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// One chart: the value of each axis at each temperature, and its value +- U as small marks
// above and below (the scatter plot has no error bars: the band is drawn by its ends).
plot::ScatterChart coefficient_chart(const std::vector<ThermalRow>& rows, bool offsets) {
  plot::ScatterChart chart;
  chart.label = offsets ? "Offsets against temperature" : "Scale against temperature";
  chart.x_label = "sensor temperature, C";
  chart.y_label = offsets ? "b(T) - b(T0), nT" : "scale change, ppm";
  const std::array<const char*, 3> axes = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    plot::ScatterSeries value, band;
    value.name = axes[a];
    value.css_class = std::string("axis-") + axes[a];
    band.name = std::string(axes[a]) + " +- U (k = 2)";
    band.css_class = value.css_class;
    band.marker = plot::Marker::kTriangle;
    for (const auto& row : rows) {
      const double v = offsets ? row.offset_nT(a) : row.scale_ppm(a);
      const double u = offsets ? row.offset_u_nT(a) : row.scale_u_ppm(a);
      const std::string unit = offsets ? " nT" : " ppm";
      value.points.push_back({row.temperature_c, v});
      value.tooltips.push_back(std::string(axes[a]) + " at " + number(row.temperature_c, 1) +
                               " C: " + number(v, 2) + " +- " + number(u, 2) + unit);
      for (double end : {v - u, v + u}) {
        band.points.push_back({row.temperature_c, end});
        band.tooltips.push_back(value.tooltips.back());
      }
    }
    chart.series.push_back(std::move(value));
    chart.series.push_back(std::move(band));
  }
  return chart;
}

}  // namespace

void section_thermal(Html& h, const solver::FitResult& r) {
  if (!r.thermal) return;
  const std::vector<ThermalRow> rows = thermal_rows(r);
  const solver::ThermalFit& f = r.thermal->fit;
  h.open("section", {{"id", "thermal"}}).element("h2", "Across temperature");
  h.element("p", "Offsets " + std::string(solver::to_string(f.order)) +
                     " and scale linear in T - T0, T0 = " + number(f.t0_c, 1) + " C, fitted from " +
                     number(r.thermal->min_c, 1) + " to " + number(r.thermal->max_c, 1) + " C. " +
                     r.thermal->choice.reason + ".");
  h.figure(plot::render_scatter(coefficient_chart(rows, true)),
           "The offsets' change from T0 at each fitted point and every 10 C between, with the "
           "ends of their expanded uncertainty (k = 2, from the parameters' covariance).");
  h.figure(plot::render_scatter(coefficient_chart(rows, false)),
           "The scale's change from T0 (1e6 s_T dT), with the ends of its expanded "
           "uncertainty (k = 2).");
  h.close("section");
}

}  // namespace rig::app::internal
