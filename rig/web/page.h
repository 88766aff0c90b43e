// The frame every page of rig serve shares (private to rig/web): the document around a body,
// its stylesheet (the report's, so that the inline report looks as it does on paper), and
// the few formatting helpers. Markup through app::Html only: every text escaped.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "http.h"
#include "rig/app/common/html.h"
#include "rig/solver/reading.h"
#include "routes.h"

namespace rig::web {

// Fixed-point with `decimals`; "-" for none or a value that is not finite.
std::string number(std::optional<double> value, int decimals);

// "x y z" with `decimals` ("-" for none). Angles: app::angles_text, by the session's axes.
std::string vector_text(const std::optional<solver::Vec3>& v, int decimals);

// Percent-encoding of a query value (RFC 3986 unreserved characters kept).
std::string url_encode(std::string_view text);
// "?a=1&b=x" from the pairs whose value is not empty.
std::string query_string(const std::vector<std::pair<std::string, std::string>>& pairs);

// Sends the page: the document with `title`, the navigation, and `body` (markup of an Html),
// with a Content-Security-Policy that lets it load nothing but `scripts` (paths on this
// server) and run no inline script.
void send_page(httplib::Response& res, const Context& context, std::string_view title,
               const app::Html& body, const std::vector<std::string>& scripts = {},
               int status = 200);

// A page route: the handler fills an Html; a failure becomes an error page with its status.
httplib::Server::Handler page_route(
    const Context& context,
    std::function<void(const Context&, const httplib::Request&, httplib::Response&)> fn);

// page_route as a heavy route (routes.h): `fn` gets its request's stop token.
httplib::Server::Handler heavy_page_route(
    const Context& context, std::function<void(const Context&, const httplib::Request&,
                                               httplib::Response&, std::stop_token)>
                                fn);

// <input type="hidden" name="csrf" value="..."> for a form of an editing server.
void csrf_field(app::Html& h, const Context& context);

}  // namespace rig::web
