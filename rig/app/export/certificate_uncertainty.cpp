#include "export/certificate_uncertainty.h"

namespace rig::app::internal {

void certificate_uncertainty(Html& h, const Certificate& c) {
  if (!c.uncertainty) return;
  const UncertaintyCheck& u = *c.uncertainty;
  if (!u.missing.empty()) {
    h.element("p", "Standard errors: no prediction to compare with (" + u.missing + ").",
              {{"class", "note"}});
    return;
  }
  const auto rows = uncertainty_rows(u);
  h.open("table", {{"class", "results"}, {"id", "uncertainty"}});
  h.element("caption", "Standard errors of the fitted parameters (A, M in ppm; b in nT)");
  for (std::size_t line = 0; line < 4; ++line) {
    h.open("tr").element(line == 0 ? "th" : "td", kUncertaintyHeaders[line]);
    for (const auto& row : rows) h.element(line == 0 ? "th" : "td", row[line], {{"class", "num"}});
    h.close("tr");
  }
  h.close("table");
  h.element("p",
            (u.unexplained ? unexplained_error_text(u) + ". " : std::string()) + "Predicted from " +
                u.basis + ".",
            {{"class", u.unexplained ? "stamp" : "note"}});
}

}  // namespace rig::app::internal
