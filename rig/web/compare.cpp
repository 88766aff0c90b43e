// Two fits side by side: /compare?a=SESSION[:FIT]&b=SESSION[:FIT] (the page) and /api/compare
// (the same comparison model as JSON). A session without :FIT means its accepted fit, else
// its latest; two sessions must be of the same sensor.
#include "rig/app/review/compare.h"

#include <nlohmann/json.hpp>

#include "page.h"
#include "rig/app/fit/fits.h"
#include "rig/app/review/report_html.h"

namespace rig::web {

namespace {

std::pair<app::FitRef, app::FitRef> refs(const httplib::Request& req) {
  const auto a = param(req, "a");
  const auto b = param(req, "b");
  if (!a || !b) throw std::invalid_argument("a and b: the two fits to compare, SESSION[:FIT] each");
  return {app::parse_fit_ref("a", *a), app::parse_fit_ref("b", *b)};
}

void compare_page(const Context& c, const httplib::Request& req, httplib::Response& res,
                  std::stop_token stop) {
  const db::Store store = c.open(app::StoreAccess::kRead);
  const auto [a, b] = refs(req);
  const app::FitComparison comparison = app::compare_fits(store, a, b, stop);
  app::Html h;
  h.element("h1", "Fit " + std::to_string(comparison.a.fit.id) + " of session " +
                      std::to_string(comparison.a.session.id) + " beside fit " +
                      std::to_string(comparison.b.fit.id) + " of session " +
                      std::to_string(comparison.b.session.id));
  h.open("p");
  for (const auto& [name, r] : {std::pair{"A", &comparison.a}, std::pair{"B", &comparison.b}})
    h.element("a",
              std::string(name) + ": session " + std::to_string(r->session.id) + ", fit " +
                  std::to_string(r->fit.id),
              {{"href", "/sessions/" + std::to_string(r->session.id) +
                            "?fit=" + std::to_string(r->fit.id) + "#report"}})
        .raw(" ")
        .element("span", app::standing_text(r->fit),
                 {{"class", "status " + app::standing_class(app::fit_standing(r->fit))},
                  {"data-fit", std::to_string(r->fit.id)}})
        .raw(" ");
  h.close("p");
  h.raw(app::render_comparison_html(comparison));
  send_page(res, c, "Compare fits", h);
}

}  // namespace

void add_compare_routes(httplib::Server& server, const Context& context) {
  server.Get("/compare", heavy_page_route(context, compare_page));
  server.Get("/api/compare",
             heavy_json_route(
                 context, [](const Context& c, const httplib::Request& req, std::stop_token stop) {
                   const db::Store store = c.open(app::StoreAccess::kRead);
                   const auto [a, b] = refs(req);
                   return app::comparison_json(app::compare_fits(store, a, b, stop));
                 }));
}

}  // namespace rig::web
