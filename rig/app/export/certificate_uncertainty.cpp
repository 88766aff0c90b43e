#include "export/certificate_uncertainty.h"

namespace rig::app::internal {

// Two lines of a table, "predicted / achieved" under each parameter's name: the page must stay
// one A4 sheet (tests/browser/certificate_browser_test.cpp), so the basis is said in short.
void certificate_uncertainty(Html& h, const Certificate& c) {
  if (!c.uncertainty) return;
  const UncertaintyCheck& u = *c.uncertainty;
  if (!u.missing.empty()) {
    h.element("p", "Standard errors: no prediction to compare with (" + u.missing + ").",
              {{"class", "note"}});
    return;
  }
  const auto rows = uncertainty_rows(u);
  h.open("table", {{"class", "results"}, {"id", "uncertainty"}}).open("tr");
  h.element("th", "Standard error");
  for (const auto& row : rows) h.element("th", row[0], {{"class", "num"}});
  h.close("tr").open("tr").element("td", "predicted / achieved");
  for (const auto& row : rows) h.element("td", row[1] + " / " + row[2], {{"class", "num"}});
  h.close("tr").close("table");
  h.element("p",
            (u.unexplained ? unexplained_error_text(u) + ". " : std::string()) +
                "A, M entries in ppm, b in nT; predicted by the stored profile's noise model for "
                "this session's attitudes and samples.",
            {{"class", u.unexplained ? "stamp" : "note"}});
}

}  // namespace rig::app::internal
