// What rig push copies of a session, and its content hash (push_content.h).
#include "push_content.h"

#include <bit>

#include "packed_fields.h"
#include "reading_blocks.h"

namespace rig::db::pushing {

const std::vector<PushColumn> kPushSession = {
    {"created", PushKind::kText},     {"updated", PushKind::kText},
    {"source", PushKind::kText},      {"sensor", PushKind::kText},
    {"operator", PushKind::kText},    {"notes", PushKind::kText},
    {"source_file", PushKind::kText}, {"source_sha256", PushKind::kText},
    {"rig_profile", PushKind::kText}, {"procedure", PushKind::kText},
    {"host", PushKind::kText},        {"tool_version", PushKind::kText},
    {"status", PushKind::kText},      {"status_reason", PushKind::kText},
    {"step_count", PushKind::kInt},   {"completed_count", PushKind::kInt},
    {"field_count", PushKind::kInt},  {"pair_count", PushKind::kInt},
    {"uuid", PushKind::kText}};
const std::vector<PushColumn> kPushStep = {{"id", PushKind::kInt},
                                           {"phase", PushKind::kText},
                                           {"idx", PushKind::kInt},
                                           {"label", PushKind::kText},
                                           {"reading_set", PushKind::kText},
                                           {"cmd_phi_deg", PushKind::kReal},
                                           {"cmd_gamma_deg", PushKind::kReal},
                                           {"cmd_theta_deg", PushKind::kReal},
                                           {"meas_phi_deg", PushKind::kReal},
                                           {"meas_gamma_deg", PushKind::kReal},
                                           {"meas_theta_deg", PushKind::kReal},
                                           {"mean_x_nt", PushKind::kReal},
                                           {"mean_y_nt", PushKind::kReal},
                                           {"mean_z_nt", PushKind::kReal},
                                           {"std_x_nt", PushKind::kReal},
                                           {"std_y_nt", PushKind::kReal},
                                           {"std_z_nt", PushKind::kReal},
                                           {"total_nt", PushKind::kReal},
                                           {"started", PushKind::kText},
                                           {"finished", PushKind::kText},
                                           {"status", PushKind::kText},
                                           {"unstable", PushKind::kInt}};
const std::vector<PushColumn> kPushSample = {
    {"step_id", PushKind::kInt}, {"t_s", PushKind::kReal},  {"x_nt", PushKind::kReal},
    {"y_nt", PushKind::kReal},   {"z_nt", PushKind::kReal}, {"temperature_c", PushKind::kReal}};
const std::vector<PushColumn> kPushBlock = {
    {"first_idx", PushKind::kInt}, {"count", PushKind::kInt}, {"reference", PushKind::kText},
    {"labels", PushKind::kText},   {"sets", PushKind::kText}, {"fields", PushKind::kBlob}};
const std::vector<PushColumn> kCentralBlock = [] {
  std::vector<PushColumn> columns = kPushBlock;
  columns.push_back({"encoding", PushKind::kText});
  return columns;
}();
const std::vector<PushColumn> kPushFit = {
    {"id", PushKind::kInt},           {"created", PushKind::kText},
    {"model", PushKind::kText},       {"loss", PushKind::kText},
    {"options", PushKind::kText},     {"parameters", PushKind::kText},
    {"statistics", PushKind::kText},  {"summary", PushKind::kText},
    {"result", PushKind::kText},      {"after_rms_nt", PushKind::kReal},
    {"status", PushKind::kText},      {"reasons", PushKind::kText},
    {"accepted_by", PushKind::kText}, {"accepted_at", PushKind::kText},
    {"cv_after", PushKind::kBlob}};
const std::vector<PushColumn> kPushEvent = {{"id", PushKind::kInt},
                                            {"time", PushKind::kText},
                                            {"kind", PushKind::kText},
                                            {"message", PushKind::kText}};
const std::vector<PushColumn> kPushTag = {{"tag", PushKind::kText}, {"created", PushKind::kText}};

std::string column_list(const std::vector<PushColumn>& columns, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < columns.size(); ++i)
    out += (i > from ? ", " : "") + std::string(columns[i].name);
  return out;
}

PushRow read_row(const Statement& s, const std::vector<PushColumn>& columns) {
  PushRow row(columns.size());
  for (std::size_t c = 0; c < columns.size(); ++c) {
    PushValue& v = row[c];
    const int at = static_cast<int>(c);
    v.kind = columns[c].kind;
    v.null = s.is_null(at);
    if (v.null) continue;
    switch (v.kind) {
      case PushKind::kInt:
        v.i = s.get_int(at);
        break;
      case PushKind::kReal:
        v.d = s.get_double(at);
        break;
      case PushKind::kText:
        v.s = s.get_text(at);
        break;
      case PushKind::kBlob: {
        const auto bytes = s.get_blob(at);
        v.b.assign(bytes.begin(), bytes.end());
        break;
      }
    }
  }
  return row;
}

PushValue int_value(int64_t i) {
  PushValue v;
  v.null = false;
  v.kind = PushKind::kInt;
  v.i = i;
  return v;
}

PushValue text_value(std::string s) {
  PushValue v;
  v.null = false;
  v.kind = PushKind::kText;
  v.s = std::move(s);
  return v;
}

PushValue blob_value(std::vector<std::byte> b) {
  PushValue v;
  v.null = false;
  v.kind = PushKind::kBlob;
  v.b = std::move(b);
  return v;
}

PushRow central_block(const Statement& row) {
  const std::vector<PushColumn> before_fields(kPushBlock.begin(), kPushBlock.end() - 1);
  PushRow out = read_row(row, before_fields);
  const auto count = static_cast<std::size_t>(out[1].i);
  const std::size_t stride = blocks::doubles_per_reading(
      out[2].s == "total" ? blocks::Reference::kTotal : blocks::Reference::kVector);
  out.push_back(blob_value(blocks::pack_decimal(row.get_blob(5), count, stride)));  // or throws
  out.push_back(text_value("decimal"));
  return out;
}

namespace {

std::vector<PushRow> read_rows(const Database& db, const std::string& sql, int64_t session_id,
                               const std::vector<PushColumn>& columns) {
  Statement query(db, sql);
  query.bind(1, session_id);
  std::vector<PushRow> rows;
  while (query.step()) rows.push_back(read_row(query, columns));
  return rows;
}

}  // namespace

SessionContent read_content(Database& db, int64_t id) {
  SessionContent c;
  auto sessions = read_rows(
      db, "SELECT " + column_list(kPushSession) + " FROM sessions WHERE id = ?", id, kPushSession);
  if (sessions.empty())
    throw NotFound("no session " + std::to_string(id) + " in " + db.path().string());
  c.session = std::move(sessions.front());
  c.steps = read_rows(
      db, "SELECT " + column_list(kPushStep) + " FROM steps WHERE session_id = ? ORDER BY id", id,
      kPushStep);
  c.samples = read_rows(db,
                        "SELECT " + column_list(kPushSample) +
                            " FROM samples WHERE step_id IN (SELECT id FROM steps WHERE "
                            "session_id = ?) ORDER BY id",
                        id, kPushSample);
  c.fits = read_rows(
      db, "SELECT " + column_list(kPushFit) + " FROM fits WHERE session_id = ? ORDER BY id", id,
      kPushFit);
  c.events = read_rows(
      db, "SELECT " + column_list(kPushEvent) + " FROM events WHERE session_id = ? ORDER BY id", id,
      kPushEvent);
  c.tags = read_rows(
      db,
      "SELECT " + column_list(kPushTag) + " FROM session_tags WHERE session_id = ? ORDER BY tag",
      id, kPushTag);
  return c;
}

// The session's reading blocks in order, each as a row of kPushBlock's columns (none is null).
void visit_blocks(const Database& db, int64_t id,
                  const std::function<void(const Statement&)>& visit) {
  Statement query(db, "SELECT " + column_list(kPushBlock) +
                          " FROM reading_blocks WHERE session_id = ? ORDER BY first_idx");
  query.bind(1, id);
  while (query.step()) visit(query);
}

void hash_before_blocks(ContentHash& hash, const SessionContent& c) {
  hash.bytes("rig-session-content-1");
  hash.rows("sessions", {c.session});
  hash.rows("steps", c.steps);
  hash.rows("samples", c.samples);
}

std::string hash_after_blocks(ContentHash& hash, const SessionContent& c) {
  hash.rows("fits", c.fits);
  hash.rows("events", c.events);
  hash.rows("session_tags", c.tags);
  return hash.hex();
}

std::string content_sha256(const Database& db, int64_t id, const SessionContent& c) {
  ContentHash hash;
  hash_before_blocks(hash, c);
  hash.blocks(db, id);
  return hash_after_blocks(hash, c);
}

}  // namespace rig::db::pushing
