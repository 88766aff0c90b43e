// The JSON report streamed (issue 25): a report of 10^6 readings as a DOM was 2.3 GiB, and a DOM
// per reading most of its time.
#include <nlohmann/json.hpp>

#include "common/json_text.h"
#include "rig/app/common/cancel.h"
#include "rig/app/review/report.h"

namespace rig::app {
namespace {

// Text gathered before it goes to the sink: a few blocks of readings.
constexpr std::size_t kPieceBytes = 1 << 20;

// One element of the result's "readings" as db::to_json(reading).dump(2) writes it, indented
// as an element of an array three levels deep (6 spaces): its keys in nlohmann's (sorted)
// order, written directly (a DOM an element was most of the time at 10^6 readings).
void append_reading(std::string& out, const solver::ReadingResult& r) {
  using namespace std::string_view_literals;  // the literals appended with their length
  out += "      {\n        \"after_nT\": "sv;
  internal::append_json_number(out, r.after_nT);
  out += ",\n        \"before_nT\": "sv;
  internal::append_json_number(out, r.before_nT);
  out += ",\n        \"cv_after_nT\": "sv;
  if (r.cv_after_nT)
    internal::append_json_number(out, *r.cv_after_nT);
  else
    out += "null"sv;
  out += ",\n        \"label\": "sv;
  internal::append_json_string(out, r.label);
  out += r.outlier ? ",\n        \"outlier\": true"sv : ",\n        \"outlier\": false"sv;
  out += ",\n        \"set\": "sv;
  internal::append_json_string(out, solver::to_string(r.set));
  out += ",\n        \"vector_residual_nT\": "sv;
  if (const auto& v = r.vector_residual_nT) {
    for (int a = 0; a < 3; ++a) {
      out += a == 0 ? "[\n          "sv : ",\n          "sv;
      internal::append_json_number(out, (*v)(a));
    }
    out += "\n        ]"sv;
  } else {
    out += "null"sv;
  }
  out += "\n      }"sv;
}

bool write_json(const Report& report, const db::Store* store, const TextSink& sink,
                const std::stop_token& stop) {
  nlohmann::json head = report_json(report, false);
  // A string no member can dump to: in dumped text every quote inside a string is escaped, so
  // `"readings": "` is the key and nothing else.
  const std::string marker = "\"readings\": \"readings streamed here\"";
  head["result"]["readings"] = "readings streamed here";
  const std::string text = head.dump(2);
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("write_report_json: no readings marker");
  // "readings" is a member of "result", itself a member of the document: its elements are
  // three levels deep (6 spaces), its closing bracket two (4).
  std::string piece = text.substr(0, at) + "\"readings\": [";
  bool any = false, refused = false;
  // A block of readings a piece: the visit looks at the stop token between blocks.
  visit_report_readings(report, store, stop, [&](std::size_t, auto readings, auto) {
    for (const auto& reading : readings) {
      piece += any ? ",\n" : "\n";
      any = true;
      append_reading(piece, reading);
    }
    if (piece.size() >= kPieceBytes) {
      refused = !sink(piece);  // the reader went away: nothing more is written
      piece.clear();
    }
    return !refused;
  });
  if (refused) return false;
  piece += any ? "\n    ]" : "]";
  piece += text.substr(at + marker.size());
  piece += '\n';
  return sink(piece);
}

TextSink stream_sink(std::ostream& out) {
  return [&out](std::string_view piece) {
    out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
    return static_cast<bool>(out);
  };
}

}  // namespace

bool write_report_json(const Report& report, const TextSink& sink, std::stop_token stop) {
  return write_json(report, nullptr, sink, stop);
}

void write_report_json(const Report& report, std::ostream& out, std::stop_token stop) {
  write_json(report, nullptr, stream_sink(out), stop);
}

bool write_report_json(const Report& report, const db::Store& store, const TextSink& sink,
                       std::stop_token stop) {
  return write_json(report, &store, sink, stop);
}

void write_report_json(const Report& report, const db::Store& store, std::ostream& out,
                       std::stop_token stop) {
  write_json(report, &store, stream_sink(out), stop);
}

}  // namespace rig::app
