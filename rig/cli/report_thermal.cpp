// The text report's section of a fit across temperature (issue 31): the model, and each
// coefficient against temperature with its uncertainty as a table (app::thermal_rows).
#include <string>

#include "output.h"
#include "report_sections.h"
#include "rig/app/review/thermal_report.h"
#include "table.h"

namespace rig::cli {

void print_thermal(std::ostream& out, const solver::FitResult& r) {
  if (!r.thermal) return;
  const solver::ThermalFit& f = r.thermal->fit;
  out << "Across temperature: offsets " << solver::to_string(f.order)
      << ", scale linear in T - T0, T0 = " << fixed(f.t0_c, 1) << " C, fitted from "
      << fixed(r.thermal->min_c, 1) << " to " << fixed(r.thermal->max_c, 1) << " C\n"
      << "  Fm_i = (1 + s_T_i dT) (A_i . F) + b_i + b_T_i dT"
      << (f.order == solver::ThermalOrder::kQuadratic ? " + b_T2_i dT^2" : "") << "\n";
  print_vector(out, "b_T", f.b1, 3);
  if (f.order == solver::ThermalOrder::kQuadratic) print_vector(out, "b_T2", f.b2, 5);
  out << "  s_T = [" << fixed(1e6 * f.s1.x(), 2) << "  " << fixed(1e6 * f.s1.y(), 2) << "  "
      << fixed(1e6 * f.s1.z(), 2) << "] ppm/C\n";
  out << "Coefficients against temperature (U, k = 2; * a point fitted, with its RMS when left "
         "out)\n";
  Table table({"T C", "b x - b0", "b y - b0", "b z - b0", "scale x ppm", "scale y ppm",
               "scale z ppm", "left out nT"});
  const auto pm = [](double v, double u, int d) { return fixed(v, d) + " +- " + fixed(u, d); };
  for (const auto& row : app::thermal_rows(r)) {
    table.add({fixed(row.temperature_c, 1) + (row.fitted_point ? " *" : ""),
               pm(row.offset_nT.x(), row.offset_u_nT.x(), 1),
               pm(row.offset_nT.y(), row.offset_u_nT.y(), 1),
               pm(row.offset_nT.z(), row.offset_u_nT.z(), 1),
               pm(row.scale_ppm.x(), row.scale_u_ppm.x(), 0),
               pm(row.scale_ppm.y(), row.scale_u_ppm.y(), 0),
               pm(row.scale_ppm.z(), row.scale_u_ppm.z(), 0),
               row.holdout_rms_nT ? fixed(*row.holdout_rms_nT, 2) : ""});
  }
  table.print(out);
  out << "  Order: " << r.thermal->choice.reason << "\n\n";
}

}  // namespace rig::cli
