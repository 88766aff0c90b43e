// The writing routes, only when rig serve runs with --allow-edit: POST only, each checked
// before anything is opened for writing (issue 14, "Security"):
//   - the form's csrf field is this server's token (a page of another site cannot read it);
//   - the request's Origin is this server (the Host was checked before routing), so that a
//     cross-origin form post is refused even by a browser that sent the token somehow;
//   - the form's uuid field is the UUID of the session at the id (issue 24): a page left open
//     while its session was deleted (and the id, before schema v10, given again) acts on
//     nothing else, 409.
// Then the same rig::app call as `rig tag`, `rig note`, `rig sensor` and `rig delete --yes`.
#include "edit.h"

#include <sstream>

namespace rig::web {

namespace {

class Forbidden : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Conflict : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Equal strings, in a time that does not depend on where they differ.
bool same_secret(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

void check_same_session(const httplib::Request& req, const Form& form, const db::Store& store) {
  const int64_t id = id_match(req);
  const std::string given = form.value("uuid");
  std::string there;
  try {
    there = store.session(id).uuid;
  } catch (const db::NotFound&) {  // gone: the page's session is not there to act on
  }
  if (given.empty() || given != there)
    throw Conflict("this page showed session " +
                   (given.empty() ? std::string("(none named)") : given) + ", and session " +
                   std::to_string(id) + " is " +
                   (there.empty() ? std::string("gone") : "another one now (" + there + ")") +
                   ": nothing was changed; reload the sessions list");
}

void check_write(const Context& c, const httplib::Request& req, const Form& form) {
  const std::string origin = req.get_header_value("Origin");
  const std::string host = req.get_header_value("Host");
  if (origin.empty() || origin != "http://" + host)
    throw Forbidden("a write must come from a page of this server (Origin '" + origin +
                    "', this server " + host + ")");
  if (!same_secret(form.value("csrf"), c.csrf_token))
    throw Forbidden("the form's CSRF token is missing or not this server's: reload the page");
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

std::string session_path(int64_t id) { return "/sessions/" + std::to_string(id); }

}  // namespace

std::string who(const httplib::Request& req) { return "rig serve client " + req.remote_addr; }

void send_not_done(httplib::Response& res, const Context& context, const std::string& why,
                   int status) {
  app::Html h;
  h.element("h1", "Not done").element("p", why, {{"class", "error"}});
  h.open("p").element("a", "Back to the sessions", {{"href", "/"}}).close("p");
  send_page(res, context, "not done", h, {}, status);
}

httplib::Server::HandlerWithContentReader write_route(const Context& context, WriteFn fn) {
  return [&context, fn = std::move(fn)](const httplib::Request& req, httplib::Response& res,
                                        const httplib::ContentReader& read_body) {
    std::string body;
    if (!read_body([&body](const char* data, std::size_t size) {
          body.append(data, size);
          return true;
        }))
      return;  // httplib has set the status: 413 beyond the limit, 400 for a body cut short
    try {
      const Form form(body);
      try {
        check_write(context, req, form);
      } catch (const Forbidden& e) {
        app::Html h;
        h.element("h1", "Refused").element("p", e.what(), {{"class", "error"}});
        send_page(res, context, "refused", h, {}, 403);
        return;
      }
      db::Store store = context.open(app::StoreAccess::kWrite);
      try {
        check_same_session(req, form, store);
      } catch (const Conflict& e) {
        send_not_done(res, context, e.what(), 409);
        return;
      }
      res.set_redirect(fn(context, req, form, store), 303);
    } catch (...) {
      const Failure failure = current_failure();
      send_not_done(res, context, failure.message, failure.status);
    }
  };
}

void add_edit_routes(httplib::Server& server, const Context& context) {
  server.Post(R"(/sessions/(\d+)/tags)",
              write_route(context, [](const Context&, const httplib::Request& req, const Form& form,
                                      db::Store& store) {
                const int64_t id = id_match(req);
                const auto add = words(form.value("add"));
                const auto remove = words(form.value("remove"));
                if (add.empty() && remove.empty()) throw std::invalid_argument("no tag given");
                if (!add.empty()) app::add_tags(store, id, add, who(req));
                if (!remove.empty()) app::remove_tags(store, id, remove, who(req));
                return session_path(id);
              }));
  server.Post(R"(/sessions/(\d+)/notes)",
              write_route(context, [](const Context&, const httplib::Request& req, const Form& form,
                                      db::Store& store) {
                const int64_t id = id_match(req);
                if (!form.has("notes")) throw std::invalid_argument("notes: missing");
                app::set_notes(store, id, form.value("notes"), who(req));
                return session_path(id);
              }));
  server.Post(R"(/sessions/(\d+)/sensor)",
              write_route(context, [](const Context&, const httplib::Request& req, const Form& form,
                                      db::Store& store) {
                const int64_t id = id_match(req);
                if (!form.has("sensor")) throw std::invalid_argument("sensor: missing");
                app::correct_sensor(store, id, form.value("sensor"), who(req));
                return session_path(id);
              }));
  server.Post(R"(/sessions/(\d+)/delete)",
              write_route(context, [](const Context&, const httplib::Request& req, const Form& form,
                                      db::Store& store) {
                app::delete_session(store, id_match(req), form.value("confirm") == "yes");
                return std::string("/");
              }));
}

}  // namespace rig::web
