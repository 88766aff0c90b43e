// The writing routes' common part (private to rig/web): a form's fields, who a write is
// recorded as, and write_route, which checks a write (edit.cpp's opening comment) before it
// calls a rig::app function. Every POST route of an editing server is one.
#pragma once

#include <functional>
#include <string>

#include "page.h"

namespace rig::web {

// A form's fields, read from its body by write_route (not by httplib, which caps a form's body
// at 8 KiB, below the documented 64 KiB of max_body_bytes: issue 24).
class Form {
 public:
  explicit Form(const std::string& body) { httplib::detail::parse_query_text(body, fields_); }
  bool has(const std::string& name) const { return fields_.count(name) > 0; }
  // The first value of `name`, "" when absent.
  std::string value(const std::string& name) const {
    const auto it = fields_.find(name);
    return it == fields_.end() ? std::string() : it->second;
  }

 private:
  httplib::Params fields_;
};

// Who a write from `req` is recorded as: "rig serve client ADDRESS".
std::string who(const httplib::Request& req);

// The page of a write that was not made: why, and the way back.
void send_not_done(httplib::Response& res, const Context& context, const std::string& why,
                   int status);

// A write route: on success a redirect (303, so that a reload does not post again) to the
// path `fn` returns; a refused write 403, a page left open on another session 409, a bad value
// 400, an unknown session 404, with a page. The body is read here, up to max_body_bytes
// (beyond it httplib answers 413).
using WriteFn =
    std::function<std::string(const Context&, const httplib::Request&, const Form&, db::Store&)>;
httplib::Server::HandlerWithContentReader write_route(const Context& context, WriteFn fn);

}  // namespace rig::web
