// A push's check of its own result (push_content.h): the session's steps and readings as a
// reader of either store gets them, hashed, so that the central copy is compared with the
// rig's through the very code that reads it (issue 24: a read that unescaped labels centrally
// went unnoticed while every push said "unchanged").
#include <bit>

#include "push_content.h"

namespace rig::db::pushing {
namespace {

void real(ContentHash& hash, double v) { hash.u64(std::bit_cast<uint64_t>(v)); }

void vec(ContentHash& hash, const std::optional<solver::Vec3>& v) {
  hash.tag(v ? 'v' : 'n');
  if (v)
    for (int k = 0; k < 3; ++k) real(hash, (*v)[k]);
}

void attitude(ContentHash& hash, const solver::Attitude& a) {
  real(hash, a.phi_deg);
  real(hash, a.gamma_deg);
  real(hash, a.theta_deg);
}

void text(ContentHash& hash, const std::optional<std::string>& s) {
  hash.tag(s ? 't' : 'n');
  if (s) hash.bytes(*s);
}

}  // namespace

std::string steps_sha256(const Store& store, int64_t session_id, const LabelCheck& each) {
  ContentHash hash;
  hash.bytes("rig-session-steps-2");
  if (store.session(session_id).source == "import") {
    // An import's steps are its readings, two each: hashed as the pairs, which costs a tenth
    // of making 2 x 10^5 step records (a push of 10^5 readings: 903 ms against 239 without).
    const auto pairs = store.reading_pairs(session_id);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const solver::ReadingPair& pair = pairs[i];
      if (each) each(pair.label, "step " + std::to_string(i) + " of phase reference");
      hash.bytes(pair.label);
      hash.bytes(solver::to_string(pair.set));
      attitude(hash, pair.attitude);
      vec(hash, pair.reference_nT);
      real(hash, pair.reference_total_nT);
      vec(hash, pair.measured_nT);
    }
    return hash.hex();
  }
  store.visit_steps(session_id, 0, std::nullopt, [&](const StepRecord& step) {
    if (each) each(step.label, "step " + std::to_string(step.index) + " of phase " + step.phase);
    hash.bytes(step.phase);
    hash.u64(static_cast<uint64_t>(step.index));
    hash.bytes(step.label);
    hash.bytes(solver::to_string(step.set));
    attitude(hash, step.commanded);
    hash.tag(step.measured ? 'a' : 'n');
    if (step.measured) attitude(hash, *step.measured);
    vec(hash, step.mean_nT);
    vec(hash, step.stddev_nT);
    hash.tag(step.total_nT ? 'r' : 'n');
    if (step.total_nT) real(hash, *step.total_nT);
    text(hash, step.started);
    text(hash, step.finished);
    hash.bytes(to_string(step.status));
    hash.tag(step.unstable ? 'u' : 's');
    hash.u64(static_cast<uint64_t>(step.sample_count));
  });
  return hash.hex();
}

}  // namespace rig::db::pushing
