// HTML built by construction (STYLE.md, 13): tags and attribute names are literals of the
// caller; every text and attribute value goes through html_escape(). What the HTML report and
// the web front end (rig serve) write their pages with.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace rig::app {

// & < > " ' as entities, and control characters other than tab and newlines as U+FFFD: safe
// in element text and in a quoted attribute value.
std::string html_escape(std::string_view text);

struct Attr {
  std::string_view name;
  std::string_view value;
};

class Html {
 public:
  Html& open(std::string_view tag, std::initializer_list<Attr> attrs = {}) {
    out_ += '<';
    out_ += tag;
    for (const Attr& a : attrs) {
      if (a.value.empty()) continue;  // class="" and the like say nothing
      out_ += ' ';
      out_ += a.name;
      out_ += "=\"" + html_escape(a.value) + '"';
    }
    out_ += '>';
    return *this;
  }
  Html& close(std::string_view tag) {
    out_ += "</";
    out_ += tag;
    out_ += '>';
    return *this;
  }
  Html& text(std::string_view text) {
    out_ += html_escape(text);
    return *this;
  }
  Html& element(std::string_view tag, std::string_view text,
                std::initializer_list<Attr> attrs = {}) {
    return open(tag, attrs).text(text).close(tag);
  }
  // An <svg> from rig::plot, which escapes its own text.
  Html& figure(const std::string& svg, std::string_view caption) {
    open("figure").raw(svg).element("figcaption", caption).close("figure");
    return *this;
  }
  // Markup from literals, rig::plot, or another Html: never text a user gave.
  Html& raw(std::string_view markup) {
    out_ += markup;
    return *this;
  }
  const std::string& str() const& { return out_; }
  std::string str() && { return std::move(out_); }

 private:
  std::string out_;
};

}  // namespace rig::app
