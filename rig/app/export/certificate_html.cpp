// The certificate as one printable A4 page. Formats the model (certificate.h) and computes
// nothing; every value goes through Html::text() or an attribute (STYLE.md, 13).
#include <cmath>
#include <cstdio>

#include "export/certificate_drift.h"
#include "export/certificate_uncertainty.h"
#include "rig/app/common/html.h"
#include "rig/app/export/certificate.h"

namespace rig::app {

namespace {

std::string cert_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

void cert_row(Html& h, std::string_view term, std::string_view value) {
  h.element("dt", term).element("dd", value);
}

void section_item(Html& h, const Certificate& c) {
  h.open("section", {{"id", "item"}}).element("h2", "1. Item, facility and procedure").open("dl");
  cert_row(h, "Sensor", c.sensor);
  cert_row(
      h, "Session",
      std::to_string(c.session_id) + " (" + c.session_source + "), recorded " + c.session_created);
  cert_row(h, "Rig profile", c.rig_profile);
  cert_row(h, "Profile SHA-256", c.profile_sha256);
  cert_row(h, "Procedure", c.procedure);
  cert_row(h, "Operator", c.operator_name);
  cert_row(h, "Fit",
           std::to_string(c.fit_id) + ": model " + c.model + ", loss " + c.loss + ", " +
               c.fit_created + (c.composed ? ", composed with the sensor's own calibration" : ""));
  cert_row(h, "Accepted", c.accepted_by + ", " + c.accepted_at);
  cert_row(h, "Standing", c.standing);
  cert_row(h, "Lab field", c.lab_field);
  if (c.temperature) cert_row(h, "Temperature", *c.temperature);
  if (!c.drift.empty()) cert_row(h, "Drift", c.drift + internal::drift_term_text(c));
  h.close("dl").close("section");
}

// In the heading, before anything else is read: a fit that failed its quality gates, or one
// that is not the session's accepted fit, says so (issue 23).
void heading_stamps(Html& h, const Certificate& c) {
  if (c.gates_overridden) {
    const CertificateOverride& o = *c.gates_overridden;
    // One paragraph, the reasons inline: the page stays one A4 sheet.
    h.open("div", {{"class", "stamp"}, {"id", "gates-overridden"}}).open("p");
    h.element("span", "quality gates overridden", {{"class", "stamp-title"}});
    h.text(" Fit " + std::to_string(c.fit_id) + " failed its quality gates; overridden by " + o.by +
           " at " + o.at + ". The gates' reasons:");
    for (std::size_t i = 0; i < o.reasons.size(); ++i)
      h.text(i ? "; " : " ").element("span", o.reasons[i], {{"class", "reason"}});
    h.text(".").close("p").close("div");
  }
  if (c.not_accepted_issued_by)
    h.element("div",
              "Fit " + std::to_string(c.fit_id) +
                  " is not the session's accepted fit: issued with --force by " +
                  *c.not_accepted_issued_by + ".",
              {{"class", "stamp"}, {"id", "not-accepted"}});
}

void section_method(Html& h, const Certificate& c) {
  h.open("section", {{"id", "method"}}).element("h2", "2. Method");
  h.element("p",
            "After Xu et al. (2012): at each attitude of a three-axis turntable the field is "
            "recorded without the carrier (the reference F) and with it (Fm). Hard iron, soft "
            "iron and the axes' non-orthogonality combine into the affine model Fm = A F + b, "
            "A = K C, b = (K + I) Fc (eq. 15), fitted by least squares; the deployed correction "
            "is F\u0302 = A\u207b\u00b9 (Fm \u2212 b) = M (Fm \u2212 b) (the scalar model fits M "
            "and b to |F| alone). The figure of merit is the total-field error "
            "e = |F\u0302| \u2212 |F|. The parameters' covariance is \u03a3 = s\u00b2 "
            "(J\u1d40 W J)\u207b\u00b9 at the solution; it is propagated to M, b and e to first "
            "order (numerical Jacobians). Expanded uncertainties are U = k u with k = 2 "
            "(about 95 % coverage for normal errors).");
  if (c.composed)
    h.element("p",
              "The correction is composed with the sensor's own calibration (fitted on the "
              "reference phase against the lab field): its errors are against |B| of the lab "
              "field, and the sensor stage's uncertainty is not propagated (taken as exact).",
              {{"class", "note"}});
  h.close("section");
}

void section_correction(Html& h, const Certificate& c) {
  h.open("section", {{"id", "correction"}})
      .element("h2", "3. Correction F\u0302 = M (Fm \u2212 b)");
  h.open("div", {{"class", "blocks"}});
  h.open("table", {{"class", "matrix"}})
      .open("caption")
      .text("M (dimensionless) \u00b1 U")
      .close("caption");
  for (int i = 0; i < 3; ++i) {
    h.open("tr");
    for (int j = 0; j < 3; ++j) {
      const CertificateParameter& p = c.correction[static_cast<std::size_t>(3 * i + j)];
      h.element("td", cert_fixed(p.value, 6) + " \u00b1 " + cert_fixed(p.expanded_uncertainty, 6),
                {{"class", "num"}});
    }
    h.close("tr");
  }
  h.close("table");
  h.open("table", {{"class", "matrix"}}).open("caption").text("b (nT) \u00b1 U").close("caption");
  for (int i = 0; i < 3; ++i) {
    const CertificateParameter& p = c.correction[static_cast<std::size_t>(9 + i)];
    h.open("tr")
        .element("td", cert_fixed(p.value, 1) + " \u00b1 " + cert_fixed(p.expanded_uncertainty, 1),
                 {{"class", "num"}})
        .close("tr");
  }
  h.close("table").close("div").close("section");
}

void section_results(Html& h, const Certificate& c) {
  h.open("section", {{"id", "results"}}).element("h2", "4. Corrected total-field error");
  if (c.results.empty()) {
    h.element("p",
              "Not available: the session's stored readings are not the ones this fit was "
              "evaluated on.",
              {{"class", "note"}});
    return void(h.close("section"));
  }
  h.open("table", {{"class", "results"}}).open("thead").open("tr");
  for (const char* title : {"Set", "n", "RMS before, nT", "RMS after, nT", "U of RMS after, nT",
                            "max |e| after, nT", "U of |F\u0302|, nT (largest)"})
    h.element("th", title);
  h.close("tr").close("thead").open("tbody");
  for (const auto& r : c.results) {
    h.open("tr").element("td", r.set).element("td", std::to_string(r.n), {{"class", "num"}});
    for (double v :
         {r.before_rms_nT, r.after_rms_nT, r.after_rms_U_nT, r.after_max_abs_nT, r.field_U_max_nT})
      h.element("td", cert_fixed(v, 1), {{"class", "num"}});
    h.close("tr");
  }
  h.close("tbody").close("table");
  h.element("p",
            "The held-out test readings were not used by the fit. U of |F\u0302| is the expanded "
            "uncertainty of a corrected total field from the parameters alone, the largest over "
            "the set's attitudes; it does not include the sensor's noise.",
            {{"class", "note"}});
  internal::certificate_uncertainty(h, c);
  h.close("section");
}

void section_signatures(Html& h, const Certificate& c) {
  h.open("section", {{"id", "signatures"}}).element("h2", "5. Statement and signatures");
  h.element("p",
            "The results relate only to the item calibrated, as mounted during the session named "
            "above. This certificate shall not be reproduced except in full.");
  h.open("div", {{"class", "signatures"}});
  for (const auto& [role, name] :
       {std::pair<const char*, const std::string*>{"Calibrated by", &c.operator_name},
        {"Approved by", &c.accepted_by}}) {
    h.open("div", {{"class", "signature"}}).element("div", "", {{"class", "line"}});
    h.element("p", std::string(role) + ": " + *name).element("p", "Date:").close("div");
  }
  h.close("div").close("section");
}

constexpr std::string_view kCertificateCss = R"css(
@page { size: A4; margin: 15mm 15mm; }
html { font: 9.5pt/1.35 "DejaVu Sans", Arial, sans-serif; color: #111; background: #fff; }
body { margin: 0 auto; max-width: 180mm; }
header { display: flex; flex-wrap: wrap; justify-content: space-between; align-items: flex-end; border-bottom: 2px solid #222; padding-bottom: 3pt; margin-bottom: 6pt; }
h1 { font-size: 16pt; margin: 0; } header p { margin: 0; text-align: right; font-size: 9pt; }
h2 { font-size: 10.5pt; margin: 7pt 0 3pt; border-bottom: 1px solid #aaa; }
section { break-inside: avoid; } p { margin: 2pt 0; text-align: justify; }
dl { display: grid; grid-template-columns: max-content 1fr; gap: 0 10pt; margin: 0; }
dt { font-weight: 600; } dd { margin: 0; overflow-wrap: anywhere; }
.blocks { display: flex; gap: 14pt; align-items: flex-start; }
table { border-collapse: collapse; font-size: 9pt; }
caption { text-align: left; font-weight: 600; padding-bottom: 2pt; }
table.matrix td { padding: 1pt 6pt; border-left: 1px solid #ccc; border-right: 1px solid #ccc; }
table.results { width: 100%; } th, table.results td { padding: 1.5pt 4pt; border-bottom: 1px solid #ddd; text-align: left; }
.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.note { color: #444; font-size: 8.5pt; }
.signatures { display: flex; gap: 30mm; margin-top: 14mm; }
.signature { flex: 1; } .signature .line { border-bottom: 1px solid #111; height: 12mm; }
.stamp { flex-basis: 100%; margin-top: 3pt; padding: 2pt 5pt; border: 2px solid #c62828; color: #8e1b1b; background: #fbe0e0; font-size: 8.5pt; line-height: 1.25; }
.stamp p { margin: 0; text-align: left; }
.stamp-title { font-weight: 700; font-size: 10pt; text-transform: uppercase; letter-spacing: 0.5pt; }
footer { margin-top: 6mm; font-size: 8pt; color: #555; border-top: 1px solid #aaa; padding-top: 2pt; }
* { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
)css";

}  // namespace

std::string render_certificate_html(const Certificate& c) {
  Html h;
  h.raw("<!DOCTYPE html>\n").open("html", {{"lang", "en"}}).open("head");
  h.raw("<meta charset=\"utf-8\">");
  h.raw(
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "style-src 'unsafe-inline'\">");
  h.open("meta", {{"name", "generator"}, {"content", "rig " + c.software_version}});
  h.element("title", "Calibration certificate " + c.number);
  h.open("style").raw(kCertificateCss).close("style").close("head").open("body");
  h.open("header").element("h1", "Calibration certificate");
  h.open("p")
      .text("No. " + c.number)
      .raw("<br>")
      .text("Issued " + c.issued)
      .raw("<br>")
      .text("Page 1 of 1")
      .close("p");
  heading_stamps(h, c);
  h.close("header");
  h.open("main");
  section_item(h, c);
  section_method(h, c);
  section_correction(h, c);
  section_results(h, c);
  section_signatures(h, c);
  h.close("main");
  h.element("footer", "Issued by rig " + c.software_version + " from session " +
                          std::to_string(c.session_id) + ", fit " + std::to_string(c.fit_id) +
                          ". Method and uncertainty: docs/certificate.md.");
  h.close("body").close("html").raw("\n");
  return std::move(h).str();
}

}  // namespace rig::app
