#include "review/report_summary.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "review/report_page_data.h"
#include "rig/db/fit_summaries.h"

namespace rig::app::internal {
namespace {

using solver::ReadingResult;
using solver::Vec3;

// Little-endian fixed-width fields, doubles as their bits.
class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<std::byte>(v)); }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void text(const std::string& s) {
    u64(s.size());
    for (const char c : s) u8(static_cast<std::uint8_t>(c));
  }
  void vec3(const Vec3& v) { f64(v.x()), f64(v.y()), f64(v.z()); }
  void reading(const ReadingResult& x) {
    text(x.label);
    u8(x.set == solver::ReadingSet::kFit ? 0 : 1);
    f64(x.before_nT), f64(x.after_nT);
    u8(x.cv_after_nT.has_value());
    if (x.cv_after_nT) f64(*x.cv_after_nT);
    u8(x.vector_residual_nT.has_value());
    if (x.vector_residual_nT) vec3(*x.vector_residual_nT);
    u8(x.outlier);
  }
  void direction(const std::optional<Vec3>& d) {
    u8(d.has_value());
    if (d) vec3(*d);
  }
  void numbered(const std::vector<NumberedReading>& list) {
    u64(list.size());
    for (const auto& [index, x, d] : list) u64(index), reading(x), direction(d);
  }
  void range(const ValueRange& r) { f64(r.lo), f64(r.hi); }
  // Most cells are empty: each count in 7-bit groups, low first (LEB128), one byte when < 128.
  void varint(std::uint64_t v) {
    for (; v >= 0x80; v >>= 7) u8(static_cast<std::uint8_t>(v | 0x80));
    u8(static_cast<std::uint8_t>(v));
  }
  void grid(const plot::DensityGrid& g) {
    u64(g.counts().size());
    for (const std::uint32_t c : g.counts()) varint(c);
  }
  std::vector<std::byte> take() { return std::move(out_); }

 private:
  std::vector<std::byte> out_;
};

// The same fields read back; any read past the end or out of range makes ok() false.
class Reader {
 public:
  explicit Reader(std::span<const std::byte> in) : in_(in) {}
  bool ok() const { return ok_; }
  bool at_end() const { return at_ == in_.size(); }
  std::uint8_t u8() {
    if (at_ >= in_.size()) return ok_ = false, 0;
    return static_cast<std::uint8_t>(in_[at_++]);
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(u8()) << (8 * k);
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  bool flag() {
    const std::uint8_t v = u8();
    if (v > 1) ok_ = false;
    return v == 1;
  }
  // A count of items of at least `bytes` each that the rest can hold.
  std::size_t count(std::size_t bytes) {
    const std::uint64_t n = u64();
    if (n > (in_.size() - std::min(at_, in_.size())) / bytes) return ok_ = false, 0;
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(n, '\0');
    for (std::size_t k = 0; k < n; ++k) s[k] = static_cast<char>(u8());
    return s;
  }
  Vec3 vec3() {
    const double x = f64(), y = f64();
    return {x, y, f64()};
  }
  ReadingResult reading() {
    ReadingResult x;
    x.label = text();
    x.set = flag() ? solver::ReadingSet::kTest : solver::ReadingSet::kFit;
    x.before_nT = f64(), x.after_nT = f64();
    if (flag()) x.cv_after_nT = f64();
    if (flag()) x.vector_residual_nT = vec3();
    x.outlier = flag();
    return x;
  }
  std::optional<Vec3> direction() { return flag() ? std::optional(vec3()) : std::nullopt; }
  std::vector<NumberedReading> numbered() {
    std::vector<NumberedReading> list(count(8 + 8 + 5 * 8));
    for (auto& [index, x, d] : list) index = u64(), x = reading(), d = direction();
    return list;
  }
  ValueRange range() {
    ValueRange r;
    r.lo = f64(), r.hi = f64();
    return r;
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; ok_; shift += 7) {
      const std::uint8_t b = u8();
      if (shift > 28) ok_ = false;  // more than a count's 32 bits
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) break;
    }
    return v;
  }
  void grid(plot::DensityGrid* g) {
    std::vector<std::uint32_t> counts(count(1));
    for (auto& c : counts) {
      const std::uint64_t v = varint();
      if (v > UINT32_MAX) ok_ = false;
      c = static_cast<std::uint32_t>(v);
    }
    if (ok_ && !g->restore_counts(std::move(counts))) ok_ = false;
  }

 private:
  std::span<const std::byte> in_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

constexpr std::uint8_t kCv = 1, kTest = 2, kResiduals = 4, kDirections = 8;

bool first_page(const ReadingPage& page) {
  return page.offset == 0 && page.limit == static_cast<int64_t>(kTableRows);
}

}  // namespace

std::vector<std::byte> encode_fit_summary(const ReportReadings& rr) {
  Writer w;
  w.u64(rr.n);
  w.u8(static_cast<std::uint8_t>((rr.cv ? kCv : 0) | (rr.test ? kTest : 0) |
                                 (rr.residuals ? kResiduals : 0) |
                                 (rr.directions ? kDirections : 0)));
  w.u64(rr.all.size());
  for (std::size_t i = 0; i < rr.all.size(); ++i)
    w.reading(rr.all[i]), w.direction(rr.all_directions[i]);
  w.numbered(rr.worst);
  w.numbered(rr.page);
  if (rr.n > kMaxMarks) {
    for (const ValueRange* r :
         {&rr.fit_before_range, &rr.fit_after_range, &rr.test_after_range, &rr.residual_range})
      w.range(*r);
    w.numbered(rr.worst_fit);
    w.numbered(rr.worst_test);
    for (const plot::DensityChart* c :
         {&rr.fit_before, &rr.fit_after, &rr.test_after, &rr.residual})
      w.grid(c->grid);
    w.grid(rr.coverage.grid(plot::Hemisphere::kUpper));
    w.grid(rr.coverage.grid(plot::Hemisphere::kLower));
  }
  return w.take();
}

std::optional<ReportReadings> decode_fit_summary(std::span<const std::byte> bytes) {
  Reader r(bytes);
  ReportReadings rr;
  rr.n = static_cast<std::size_t>(r.u64());
  const std::uint8_t flags = r.u8();
  rr.cv = flags & kCv, rr.test = flags & kTest, rr.residuals = flags & kResiduals;
  rr.directions = flags & kDirections;
  const std::size_t all = r.count(1 + 8 + 8 + 8 + 8 + 3);
  for (std::size_t i = 0; i < all && r.ok(); ++i) {
    rr.all.push_back(r.reading());
    rr.all_directions.push_back(r.direction());
  }
  rr.worst = r.numbered();
  rr.page = r.numbered();
  if (rr.n > kMaxMarks) {
    for (ValueRange* v :
         {&rr.fit_before_range, &rr.fit_after_range, &rr.test_after_range, &rr.residual_range})
      *v = r.range();
    rr.worst_fit = r.numbered();
    rr.worst_test = r.numbered();
    draw_densities(&rr);
    for (plot::DensityChart* c : {&rr.fit_before, &rr.fit_after, &rr.test_after, &rr.residual})
      r.grid(&c->grid);
    r.grid(&rr.coverage.grid(plot::Hemisphere::kUpper));
    r.grid(&rr.coverage.grid(plot::Hemisphere::kLower));
  } else if (rr.all.size() != rr.n) {
    return std::nullopt;
  }
  if (!r.ok() || !r.at_end()) return std::nullopt;
  return rr;
}

void store_fit_summary(db::Store& store, int64_t session_id, int64_t fit_id,
                       std::span<const ReadingResult> made, const solver::ReadingColumns* fitted) {
  // Read as the page reads it (render_report_sections), but for what a fit just made has in
  // memory: the same bits (tests/db/store_scale_test.cpp, tests/app/fit_summary_test.cpp). Its
  // readings, and when the page would take each one's field from its stored pair, the pairs
  // too: then the store is not read again (at 10^6 readings, 0.35 s of CPU, issue 25).
  const Report report = load_report(store, session_id, fit_id, db::FitReadings::kWithout);
  const PageData data = read_page_data(report, store);
  const ReadingPage first{0, static_cast<int64_t>(kTableRows)};
  const bool in_memory =
      data.fields_from_pairs && fitted && !made.empty() && fitted->size() == made.size();
  const ReportReadings rr = in_memory ? read_report_readings(made, fitted->measured(), first)
                                      : read_report_readings(
                                            report, store, first,
                                            [&data](const auto& reading, const auto* pair) {
                                              return data.direction_of(reading, pair);
                                            },
                                            {}, made);
  db::put_fit_summary(store, fit_id, kFitSummaryVersion, encode_fit_summary(rr));
}

std::optional<ReportReadings> summarized_readings(const Report& report, const db::Store& store,
                                                  const ReadingPage& page,
                                                  const std::stop_token& stop) {
  if (!report.readings_in_store || report.fit.id == 0) return std::nullopt;
  const auto stored = db::fit_summary(store, report.fit.id);
  if (!stored || stored->version != kFitSummaryVersion) return std::nullopt;
  std::optional<ReportReadings> rr = decode_fit_summary(stored->bytes);
  if (!rr || first_page(page)) return rr;
  // Another page's rows: of every reading when the summary holds them all, else read up to the
  // page's last (the page's directions are drawn nowhere).
  rr->page.clear();
  const auto offset = static_cast<std::size_t>(std::max<int64_t>(0, page.offset));
  const auto limit = static_cast<std::size_t>(std::max<int64_t>(0, page.limit));
  const std::size_t end = offset + std::min(limit, rr->n);
  if (rr->n <= kMaxMarks) {
    for (std::size_t i = offset; i < std::min(end, rr->n); ++i)
      rr->page.push_back({i, rr->all[i], rr->all_directions[i]});
    return rr;
  }
  if (limit == 0 || offset >= rr->n) return rr;
  visit_report_readings(report, &store, stop, [&](std::size_t first, auto readings, auto) {
    for (std::size_t k = 0; k < readings.size(); ++k)
      if (first + k >= offset && first + k < end) rr->page.push_back({first + k, readings[k], {}});
    return first + readings.size() < end;
  });
  return rr;
}

}  // namespace rig::app::internal
