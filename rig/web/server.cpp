#include "rig/web/server.h"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <random>
#include <stdexcept>
#include <thread>

#include "connections.h"
#include "http.h"
#include "rig/app/common/cancel.h"
#include "rig/db/csv_import.h"
#include "rig/db/utf8.h"
#include "rig/solver/fit.h"
#include "routes.h"

namespace rig::web {

namespace {

// 256 bits from the system's random source (std::random_device reads getrandom/urandom on
// Linux), as hex: the token a cross-site page cannot know.
std::string random_token() {
  std::random_device source;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 8; ++i) {
    const auto word = static_cast<uint32_t>(source());
    for (int shift = 28; shift >= 0; shift -= 4) token += kHex[(word >> shift) & 0xf];
  }
  return token;
}

// The Host values that name this server: what a browser sends for a URL of ours. Anything
// else is a page of another site that had its name resolve to us (DNS rebinding).
bool host_is_ours(const std::string& host, const std::string& bind, int port) {
  const std::string suffix = ":" + std::to_string(port);
  for (const std::string& name :
       {std::string("127.0.0.1"), std::string("localhost"), std::string("[::1]"), bind,
        bind.find(':') != std::string::npos ? "[" + bind + "]" : bind})
    if (host == name + suffix) return true;
  return false;
}

// The first part of a request that is not valid UTF-8 once decoded (its path, a query field's
// name or value), named; nullopt when all are. JSON can carry nothing else, and a
// route would fail on it later with a 500.
std::optional<std::string> not_utf8(const httplib::Request& req) {
  if (!db::valid_utf8(req.path)) return "the path";
  for (const auto& [name, value] : req.params) {
    if (!db::valid_utf8(name)) return std::string("a query field's name");
    if (!db::valid_utf8(value)) return "the query field '" + name + "'";
  }
  return std::nullopt;
}

}  // namespace

Failure current_failure() noexcept {
  try {
    throw;
  } catch (const app::Cancelled& e) {
    return {503, e.what()};
  } catch (const db::NotFound& e) {
    return {404, e.what()};
  } catch (const db::LeaseHeld& e) {
    return {409, e.what()};
  } catch (const db::AcceptConflict& e) {
    return {409, e.what()};
  } catch (const db::InputError& e) {
    return {400, e.what()};
  } catch (const solver::DataError& e) {
    return {400, e.what()};
  } catch (const std::invalid_argument& e) {
    return {400, e.what()};
  } catch (const db::Error& e) {
    return {500, "database error: " + e.reason()};
  } catch (const std::exception& e) {
    return {500, e.what()};
  } catch (...) {
    return {500, "unknown error"};
  }
}

std::optional<std::string> param(const httplib::Request& req, const std::string& name) {
  if (!req.has_param(name.c_str())) return std::nullopt;
  std::string value = req.get_param_value(name.c_str());
  if (value.empty()) return std::nullopt;
  return value;
}

int64_t int_param(const httplib::Request& req, const std::string& name, int64_t fallback,
                  int64_t min, int64_t max) {
  const auto text = param(req, name);
  if (!text) return fallback;
  int64_t value = 0;
  const auto [end, error] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (error != std::errc() || end != text->data() + text->size() || value < min || value > max)
    throw std::invalid_argument(name + ": '" + *text + "' is not a whole number from " +
                                std::to_string(min) + " to " + std::to_string(max));
  return value;
}

int64_t id_match(const httplib::Request& req, std::size_t group) {
  const std::string text = req.matches[static_cast<int>(group)].str();
  int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw db::NotFound("no such id: " + text);  // digits beyond int64: nothing has that id
  return value;
}

std::size_t default_max_heavy_requests() {
  return std::max(1U, std::thread::hardware_concurrency());
}

struct Server::Impl {
  explicit Impl(ServeOptions options)
      : context{std::move(options), random_token(), nullptr}, http(context.options) {
    context.heavy = std::make_shared<HeavyRequests>(context.options.max_heavy_requests);
  }

  Context context;
  HttpServer http;  // reads context.options for as long as it runs
  int port = 0;
  // httplib's stop() acts only once its listen loop runs: a stop asked before that must not be
  // lost (run() checks it), nor one asked while run() is starting (stop() waits for the loop).
  std::atomic<bool> stop_requested{false};
  std::atomic<bool> run_active{false};
};

Server::Server(ServeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  const ServeOptions& o = impl_->context.options;
  httplib::Server& http = impl_->http;

  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which would let another process of
  // this user bind our port beside us and take a share of the connections.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  http.set_payload_max_length(o.max_body_bytes);
  // Reads are bounded by HttpServer's stream (connections.h); the write timeout is also the
  // socket's SO_SNDTIMEO, which httplib sets; the keep-alive values only set what a
  // response's Keep-Alive header says.
  http.set_write_timeout(o.write_timeout);
  http.set_keep_alive_timeout(o.keep_alive_timeout.count());
  http.set_keep_alive_max_count(o.keep_alive_requests);
  // Referrer-Policy same-origin, not no-referrer: under no-referrer a browser sends
  // "Origin: null" with every form post (Fetch, "serializing a request origin"), and the
  // writes, which must come from this server's origin (edit.cpp), were refused from a real
  // browser (issue 26, found by clicking the accept form in chromium). Other sites still get
  // no referrer.
  http.set_default_headers({{"X-Content-Type-Options", "nosniff"},
                            {"X-Frame-Options", "DENY"},
                            {"Referrer-Policy", "same-origin"},
                            {"Cache-Control", "no-store"}});

  if (o.port == 0) {
    impl_->port = http.bind_to_any_port(o.bind_address);
  } else {
    impl_->port = http.bind_to_port(o.bind_address, o.port) ? o.port : -1;
  }
  if (impl_->port > 0) impl_->http.widen_backlog();
  if (impl_->port <= 0)
    throw BindError("cannot listen on " + o.bind_address + ":" + std::to_string(o.port) +
                    " (in use, or not an address of this machine)");

  const std::string bind = o.bind_address;
  const int port = impl_->port;
  using Handled = httplib::Server::HandlerResponse;
  http.set_pre_routing_handler([bind, port](const httplib::Request& req, httplib::Response& res) {
    if (HttpServer::over_capacity(req)) {
      res.set_header("Retry-After", "1");
      send_error(req, res, 503,
                 "the server has too many connections open (from this address or in all): try "
                 "again in a moment");
      return Handled::Handled;
    }
    if (!host_is_ours(req.get_header_value("Host"), bind, port)) {
      send_error(req, res, 421, "this server answers only to its own address");  // Misdirected
      return Handled::Handled;
    }
    if (req.method != "GET" && req.method != "HEAD" && req.method != "POST") {
      send_error(req, res, 405, "method not allowed");
      return Handled::Handled;
    }
    if (const auto bad = not_utf8(req)) {
      send_error(req, res, 400, *bad + " is not valid UTF-8");
      return Handled::Handled;
    }
    return Handled::Unhandled;
  });
  // httplib's own refusals (413 beyond the body limit, 400 for a request it cannot parse or
  // one not read by its deadline, 404 where no route matches) have no body: they get one.
  const std::size_t max_body = o.max_body_bytes;
  http.set_error_handler([max_body](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    if (res.status == 413)
      send_error(req, res, 413,
                 "the request's body is larger than " + std::to_string(max_body) + " bytes");
    else if (res.status == 404)
      send_error(req, res, 404, "no such page: " + req.path);
    else
      send_error(req, res, res.status, "the request could not be read");
  });

  add_compare_routes(http, impl_->context);  // before /api/.* takes every other API path
  add_batch_routes(http, impl_->context);
  add_live_routes(http, impl_->context);
  add_api_routes(http, impl_->context);
  add_page_routes(http, impl_->context);
  add_review_routes(http, impl_->context);
  if (o.allow_edit) add_edit_routes(http, impl_->context);
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }

const std::string& Server::bind_address() const { return impl_->context.options.bind_address; }

std::string Server::url() const {
  const std::string& host = bind_address();
  return "http://" + (host.find(':') != std::string::npos ? "[" + host + "]" : host) + ":" +
         std::to_string(port());
}

void Server::run() {
  impl_->run_active = true;
  if (!impl_->stop_requested) impl_->http.listen_after_bind();
  impl_->run_active = false;
}

void Server::stop() {
  impl_->stop_requested = true;
  // Heavy work in flight ends at its next check (app::Cancelled), so that the threads httplib
  // joins once its loop ends are free within a second, not after every report is done.
  impl_->context.heavy->stop_all();
  while (impl_->run_active && !impl_->http.is_running()) std::this_thread::yield();
  impl_->http.stop();
}

}  // namespace rig::web
