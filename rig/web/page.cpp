#include "page.h"

#include <cmath>
#include <cstdio>

#include "rig/app/review/report_html.h"

namespace rig::web {

namespace {

// What the pages add to the report's stylesheet: the navigation, lists and forms.
constexpr std::string_view kWebCss = R"css(
body { max-width: 1200px; }
nav { display: flex; gap: 14pt; align-items: baseline; border-bottom: 1px solid #bbb; margin-bottom: 8pt; padding-bottom: 4pt; }
nav .brand { font-weight: 700; font-size: 12pt; }
form.filters { display: flex; flex-wrap: wrap; gap: 4pt 10pt; align-items: end; margin: 6pt 0; }
form.filters label, form.edit label { display: flex; flex-direction: column; font-size: 8.5pt; color: #444; }
form.edit { display: flex; gap: 6pt; align-items: end; margin: 4pt 0; flex-wrap: wrap; }
input, select, textarea, button { font: inherit; font-size: 9pt; }
.pager { margin: 4pt 0; display: flex; gap: 10pt; }
.tag { display: inline-block; background: #e8eef7; border: 1px solid #9fb3d1; border-radius: 8pt; padding: 0 6pt; margin: 0 3pt 2pt 0; font-size: 8.5pt; }
.unstable { color: #8e1b1b; font-weight: 700; }
tr.accepted td { background: #eef8ee; }
tr.overridden td { background: #fff0dc; }
td.fit .reasons, td.newer { font-size: 8.5pt; }
table.steps td.num { white-space: nowrap; }
tr.selected td { outline: 1px solid #1f77b4; }
.notes { white-space: pre-wrap; background: #f6f6f6; padding: 4pt; }
.danger { border: 1px solid #c62828; padding: 4pt; }
.error { color: #8e1b1b; font-weight: 700; }
div.report { border-top: 2px solid #333; margin-top: 10pt; padding-top: 6pt; }
)css";

}  // namespace

std::string number(std::optional<double> value, int decimals) {
  if (!value || !std::isfinite(*value)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, *value);
  return text;
}

std::string vector_text(const std::optional<solver::Vec3>& v, int decimals) {
  if (!v) return "-";
  return number(v->x(), decimals) + " " + number(v->y(), decimals) + " " + number(v->z(), decimals);
}

std::string url_encode(std::string_view text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += ch;
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

std::string query_string(const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::string out;
  for (const auto& [name, value] : pairs) {
    if (value.empty()) continue;
    out += (out.empty() ? "?" : "&") + url_encode(name) + "=" + url_encode(value);
  }
  return out;
}

void send_page(httplib::Response& res, const Context& context, std::string_view title,
               const app::Html& body, const std::vector<std::string>& scripts, int status) {
  app::Html h;
  h.raw("<!DOCTYPE html>\n").open("html", {{"lang", "en"}}).open("head");
  h.raw("<meta charset=\"utf-8\">");
  h.raw("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">");
  h.open("meta", {{"name", "generator"}, {"content", "rig " + context.options.software_version}});
  h.element("title", std::string(title) + " - rig");
  h.open("style").raw(app::report_html_css()).raw(kWebCss).close("style");
  for (const auto& src : scripts)
    h.open("script", {{"src", src}, {"defer", "defer"}}).close("script");
  h.close("head").open("body");
  h.open("nav").element("span", "rig", {{"class", "brand"}});
  h.element("a", "Sessions", {{"href", "/"}});
  h.element("span", context.options.allow_edit ? "editing allowed" : "read-only",
            {{"class", "note"}});
  h.close("nav").open("main").raw(body.str()).close("main").close("body").close("html");
  res.status = status;
  // The page may load only its own scripts and style, and may post forms only to us.
  res.set_header("Content-Security-Policy",
                 std::string("default-src 'none'; style-src 'unsafe-inline'; img-src data:; ") +
                     (scripts.empty() ? "" : "script-src 'self'; connect-src 'self'; ") +
                     "form-action 'self'; frame-ancestors 'none'; base-uri 'none'");
  res.set_content(std::move(h).str(), "text/html; charset=utf-8");
}

void send_error(const httplib::Request& req, httplib::Response& res, int status,
                const std::string& message) {
  if (req.path.rfind("/api/", 0) == 0) {
    send_json(res, {{"error", message}, {"status", status}}, status);
    return;
  }
  const std::string title = "HTTP status " + std::to_string(status);
  app::Html h;
  h.raw("<!DOCTYPE html>\n").open("html", {{"lang", "en"}}).open("head");
  h.raw("<meta charset=\"utf-8\">").element("title", title + " - rig").close("head");
  h.open("body").element("h1", title).element("p", message).close("body").close("html");
  res.status = status;
  res.set_header("Content-Security-Policy", "default-src 'none'; frame-ancestors 'none'");
  res.set_content(std::move(h).str(), "text/html; charset=utf-8");
}

httplib::Server::Handler page_route(
    const Context& context,
    std::function<void(const Context&, const httplib::Request&, httplib::Response&)> fn) {
  return [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res) {
    try {
      fn(context, req, res);
    } catch (...) {
      const Failure failure = current_failure();
      app::Html h;
      h.element("h1", failure.status == 404 ? "Not found" : "Cannot show this");
      h.element("p", failure.message, {{"class", "error"}});
      h.open("p").element("a", "Back to the sessions", {{"href", "/"}}).close("p");
      send_page(res, context, "error", h, {}, failure.status);
    }
  };
}

httplib::Server::Handler heavy_page_route(
    const Context& context, std::function<void(const Context&, const httplib::Request&,
                                               httplib::Response&, std::stop_token)>
                                fn) {
  return heavy_route(
      context, [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res,
                                              std::stop_token stop) {
        page_route(context, [&](const Context& c, const httplib::Request& r, httplib::Response& s) {
          fn(c, r, s, stop);
        })(req, res);
      });
}

void csrf_field(app::Html& h, const Context& context) {
  h.open("input", {{"type", "hidden"}, {"name", "csrf"}, {"value", context.csrf_token}});
}

}  // namespace rig::web
