#include "review/uncertainty_html.h"

namespace rig::app::internal {

void section_uncertainty(Html& h, const UncertaintyCheck& check) {
  h.open("section", {{"id", "uncertainty"}}).element("h2", "Predicted beside achieved");
  if (!check.missing.empty()) {
    h.element("p", "No prediction: " + check.missing + ".");
    h.close("section");
    return;
  }
  if (check.unexplained) h.element("p", unexplained_error_text(check), {{"class", "warning"}});
  h.element("p",
            "Standard errors as the fit achieved them and as the noise model predicts them "
            "for this session's design: " +
                check.basis + ".");
  h.open("table", {{"class", "uncertainty"}}).open("thead").open("tr");
  for (std::size_t i = 0; i < std::size(kUncertaintyHeaders); ++i)
    h.element("th", kUncertaintyHeaders[i], {{"class", i > 0 && i < 4 ? "num" : ""}});
  h.close("tr").close("thead").open("tbody");
  for (const auto& row : uncertainty_rows(check)) {
    h.open("tr");
    for (std::size_t i = 0; i < row.size(); ++i)
      h.element("td", row[i], {{"class", i > 0 && i < 4 ? "num" : ""}});
    h.close("tr");
  }
  h.close("tbody").close("table");
  if (const std::string test = test_after_rms_text(check); !test.empty()) h.element("p", test);
  h.close("section");
}

}  // namespace rig::app::internal
