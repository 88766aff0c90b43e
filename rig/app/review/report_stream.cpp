// The JSON report streamed (issue 25): a report of 10^6 readings as a DOM was 2.3 GiB.
#include <nlohmann/json.hpp>

#include "rig/app/common/cancel.h"
#include "rig/app/review/report.h"
#include "rig/db/fit_json.h"

namespace rig::app {
namespace {

// Readings between two looks at the stop token and two pieces for the sink.
constexpr std::size_t kBlock = 4096;

// JSON text as a member of a document dumped with indent 2, `spaces` deep.
void append_indented(std::string& out, const std::string& text, int spaces) {
  const std::string pad(static_cast<std::size_t>(spaces), ' ');
  out += pad;
  for (const char c : text) {
    out += c;
    if (c == '\n') out += pad;
  }
}

}  // namespace

bool write_report_json(const Report& report, const TextSink& sink, std::stop_token stop) {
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
  const auto& readings = report.fit.result.readings;
  for (std::size_t i = 0; i < readings.size(); ++i) {
    piece += i == 0 ? "\n" : ",\n";
    append_indented(piece, db::to_json(readings[i]).dump(2), 6);
    if ((i + 1) % kBlock == 0) {
      throw_if_cancelled(stop);
      if (!sink(piece)) return false;
      piece.clear();
    }
  }
  piece += readings.empty() ? "]" : "\n    ]";
  piece += text.substr(at + marker.size());
  piece += '\n';
  return sink(piece);
}

void write_report_json(const Report& report, std::ostream& out, std::stop_token stop) {
  write_report_json(
      report,
      [&out](std::string_view piece) {
        out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
        return static_cast<bool>(out);
      },
      std::move(stop));
}

}  // namespace rig::app
