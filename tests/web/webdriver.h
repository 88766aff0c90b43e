// Debian's chromium driven over WebDriver (W3C) by its chromedriver (package chromium-driver),
// for the tests that click what a person clicks: chromedriver on a free port of 127.0.0.1 (it
// prints the port it took), plain HTTP JSON to it, a headless browser with a private profile
// and download folder. No mock of a browser: a test skips, and only skips, when chromium or
// chromedriver is not installed.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>
#ifdef _res  // <resolv.h>, through httplib.h; Eigen names parameters _res
#undef _res
#endif

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <thread>

#include "chromium.h"
#include "process.h"

namespace rig::web::testing {

// Standard base64, as WebDriver's screenshot is sent.
inline std::string base64_decode(const std::string& text) {
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;  // padding
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  return out;
}

class WebDriver {
 public:
  // chromedriver and a browser session; `downloads` is where a clicked download lands.
  WebDriver(const std::string& chromium, const std::string& chromedriver,
            const std::filesystem::path& scratch)
      : downloads_(scratch / "downloads") {
    std::filesystem::create_directories(scratch / "chromedriver");
    std::filesystem::create_directories(downloads_);
    driver_ = std::make_unique<rig::testing::ChildProcess>(
        std::vector<std::string>{chromedriver, "--port=0"}, scratch / "chromedriver");
    const std::regex ready(R"(started successfully on port (\d+))");
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    int port = 0;
    while (!port && std::chrono::steady_clock::now() < deadline && driver_->running()) {
      std::smatch m;
      const std::string out = rig::testing::read_text(scratch / "chromedriver" / "child.stdout");
      if (std::regex_search(out, m, ready)) port = std::stoi(m[1]);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));  // waiting, not asserting
    }
    if (!port) throw std::runtime_error("chromedriver did not start");
    http_ = std::make_unique<httplib::Client>("127.0.0.1", port);
    http_->set_read_timeout(60);
    const nlohmann::json options = {
        {"binary", chromium},
        {"args",
         {"--headless", "--no-sandbox", "--disable-gpu", "--window-size=1200,1800",
          "--user-data-dir=" + (scratch / "chromium-profile").string()}},
        {"prefs",
         {{"download.default_directory", downloads_.string()},
          {"download.prompt_for_download", false}}}};
    const nlohmann::json made =
        call("POST", "/session",
             {{"capabilities", {{"alwaysMatch", {{"goog:chromeOptions", options}}}}}});
    session_ = "/session/" + made.at("sessionId").get<std::string>();
    // Headless chromium saves downloads only where it is told to, through the DevTools call.
    call("POST", session_ + "/goog/cdp/execute",
         {{"cmd", "Browser.setDownloadBehavior"},
          {"params", {{"behavior", "allow"}, {"downloadPath", downloads_.string()}}}});
  }
  ~WebDriver() {
    if (!session_.empty() && http_) http_->Delete(session_);
  }
  WebDriver(const WebDriver&) = delete;
  WebDriver& operator=(const WebDriver&) = delete;

  void go(const std::string& url) { call("POST", session_ + "/url", {{"url", url}}); }
  std::string url() { return call("GET", session_ + "/url").get<std::string>(); }
  std::string source() { return call("GET", session_ + "/source").get<std::string>(); }
  // The element of `css`, or none when the page has none.
  std::optional<std::string> find(const std::string& css) {
    const auto res = http_->Post(session_ + "/element",
                                 nlohmann::json{{"using", "css selector"}, {"value", css}}.dump(),
                                 "application/json");
    if (!res || res->status == 404) return std::nullopt;
    const nlohmann::json body = nlohmann::json::parse(res->body);
    if (res->status != 200) throw std::runtime_error("WebDriver: " + res->body);
    return body.at("value").begin().value().get<std::string>();
  }
  std::string element(const std::string& css) {
    const auto e = find(css);
    if (!e) throw std::runtime_error("no element " + css + " on " + url());
    return *e;
  }
  void click(const std::string& css) {
    call("POST", session_ + "/element/" + element(css) + "/click", nlohmann::json::object());
  }
  void type(const std::string& css, const std::string& text) {
    call("POST", session_ + "/element/" + element(css) + "/value", {{"text", text}});
  }
  // Whether the current URL contains `part`, or the page's source `text`, within 30 s: a click
  // returns before the navigation it starts (a form's POST and its redirect) has ended.
  bool wait_for_url(const std::string& part) {
    return wait([&] { return url().find(part) != std::string::npos; });
  }
  bool wait_for_text(const std::string& text) {
    return wait([&] { return source().find(text) != std::string::npos; });
  }
  std::string screenshot_png() {
    return base64_decode(call("GET", session_ + "/screenshot").get<std::string>());
  }
  // The file `name` once chromium has saved it whole (it writes NAME.crdownload first); ""
  // after 30 s.
  std::string downloaded(const std::string& name) {
    const auto file = downloads_ / name;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      if (std::filesystem::exists(file) &&
          !std::filesystem::exists(downloads_ / (name + ".crdownload")))
        return rig::testing::read_text(file);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // waiting, not asserting
    }
    return {};
  }
  const std::filesystem::path& downloads() const { return downloads_; }

 private:
  template <class Done>
  bool wait(Done done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));  // waiting, not asserting
    }
    return true;
  }
  nlohmann::json call(const std::string& method, const std::string& path,
                      const nlohmann::json& body = nullptr) {
    const auto res =
        method == "GET" ? http_->Get(path) : http_->Post(path, body.dump(), "application/json");
    if (!res) throw std::runtime_error("WebDriver: no answer to " + method + " " + path);
    if (res->status != 200)
      throw std::runtime_error("WebDriver " + method + " " + path + ": " + res->body);
    return nlohmann::json::parse(res->body).at("value");
  }

  std::filesystem::path downloads_;
  std::unique_ptr<rig::testing::ChildProcess> driver_;
  std::unique_ptr<httplib::Client> http_;
  std::string session_;
};

// chromium and chromedriver, or none (the test then skips).
inline std::optional<std::pair<std::string, std::string>> find_webdriver() {
  const auto chromium = rig::testing::find_chromium();
  const auto driver = rig::testing::find_on_path({"chromedriver"});
  if (!chromium || !driver) return std::nullopt;
  return std::pair{*chromium, *driver};
}

}  // namespace rig::web::testing
