#include "fault_plan.h"

#include <charconv>
#include <string>

#include "rig/drivers/errors.h"

namespace rig::drivers {

namespace {

[[noreturn]] void bad(std::string_view spec, const std::string& why) {
  throw ProfileError("--fault", 0,
                     "'" + std::string(spec) + "': " + why +
                         " (expected KIND[=VALUE][@N|@SECONDSs][xCOUNT], KIND = delay, drop, "
                         "exception, close, fault, estop, stuck, short, noise, ignore or silence; "
                         "/SLOT after noise or silence)");
}

template <typename T>
T number(std::string_view spec, std::string_view text, const char* what) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty()) {
    bad(spec, std::string("bad ") + what + " '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

bool fires_once(FaultSpec::Kind kind) {
  using Kind = FaultSpec::Kind;
  return kind == Kind::kFault || kind == Kind::kEstop || kind == Kind::kStuck ||
         kind == Kind::kShort || kind == Kind::kNoise || kind == Kind::kIgnore ||
         kind == Kind::kSilence;
}

FaultSpec parse_fault(std::string_view spec) {
  FaultSpec f;
  std::string_view rest = spec;
  std::string_view count_text, at_text, value_text;
  if (const auto slash = rest.rfind('/'); slash != std::string_view::npos) {
    f.slot = std::string(rest.substr(slash + 1));
    rest = rest.substr(0, slash);
    if (f.slot.empty()) bad(spec, "no magnetometer named after '/'");
  }
  if (const auto x = rest.rfind('x'); x != std::string_view::npos && x > rest.find('@') &&
                                      rest.find('@') != std::string_view::npos) {
    count_text = rest.substr(x + 1);
    rest = rest.substr(0, x);
  }
  if (const auto at = rest.find('@'); at != std::string_view::npos) {
    at_text = rest.substr(at + 1);
    rest = rest.substr(0, at);
  }
  if (const auto eq = rest.find('='); eq != std::string_view::npos) {
    value_text = rest.substr(eq + 1);
    rest = rest.substr(0, eq);
  }
  using Kind = FaultSpec::Kind;
  if (rest == "delay")
    f.kind = Kind::kDelay;
  else if (rest == "drop")
    f.kind = Kind::kDrop;
  else if (rest == "exception")
    f.kind = Kind::kException;
  else if (rest == "close")
    f.kind = Kind::kClose;
  else if (rest == "fault")
    f.kind = Kind::kFault;
  else if (rest == "estop")
    f.kind = Kind::kEstop;
  else if (rest == "stuck")
    f.kind = Kind::kStuck;
  else if (rest == "short")
    f.kind = Kind::kShort;
  else if (rest == "noise")
    f.kind = Kind::kNoise;
  else if (rest == "ignore")
    f.kind = Kind::kIgnore;
  else if (rest == "silence")
    f.kind = Kind::kSilence;
  else
    bad(spec, "unknown kind '" + std::string(rest) + "'");
  if (!f.slot.empty() && f.kind != Kind::kNoise && f.kind != Kind::kSilence)
    bad(spec, "only noise and silence take a /SLOT");
  if (f.kind == Kind::kDelay) {
    if (value_text.size() > 2 && value_text.substr(value_text.size() - 2) == "ms") {
      value_text.remove_suffix(2);
    }
    f.delay = std::chrono::milliseconds(number<long>(spec, value_text, "delay"));
  } else if (f.kind == Kind::kNoise) {
    if (value_text.size() > 2 && value_text.substr(value_text.size() - 2) == "nT") {
      value_text.remove_suffix(2);
    }
    f.noise_nt = number<double>(spec, value_text, "noise");
    if (!(f.noise_nt >= 0)) bad(spec, "the noise must be zero or positive (nT)");
  } else if (f.kind == Kind::kStuck || f.kind == Kind::kShort) {
    if (value_text == "gamma")
      f.axis = 1;
    else if (value_text == "theta")
      f.axis = 2;
    else if (!value_text.empty() && value_text != "phi")
      bad(spec, "the axis must be phi, gamma or theta, not '" + std::string(value_text) + "'");
  } else if (!value_text.empty()) {
    bad(spec, "only delay, stuck, short and noise take a value");
  }
  if (!at_text.empty()) {
    if (at_text.back() == 's') {
      if (!fires_once(f.kind))
        bad(spec,
            "only fault, estop, stuck, short, noise, ignore and silence trigger after seconds");
      at_text.remove_suffix(1);
      f.after_seconds = number<double>(spec, at_text, "seconds");
      f.after_requests = UINT64_MAX;
    } else {
      f.after_requests = number<std::uint64_t>(spec, at_text, "request count");
    }
  }
  if (!count_text.empty()) f.count = number<std::uint64_t>(spec, count_text, "count");
  return f;
}

namespace sim {

void FaultPlan::add(const FaultSpec& fault, std::uint64_t requests_so_far, double now_s) {
  Armed a{fault, 0, std::nullopt, false};
  a.first =
      fault.after_requests == UINT64_MAX ? UINT64_MAX : requests_so_far + fault.after_requests + 1;
  if (fault.after_seconds) a.at_s = now_s + *fault.after_seconds;
  armed_.push_back(a);
}

FaultPlan::Action FaultPlan::on_request(std::uint64_t request, double now_s) {
  Action act;
  for (Armed& a : armed_) {
    using Kind = FaultSpec::Kind;
    const Kind kind = a.spec.kind;
    if (fires_once(kind)) {
      if (!a.fired && (request >= a.first || (a.at_s && now_s >= *a.at_s))) {
        a.fired = true;
        if (kind == Kind::kFault) act.raise_fault = true;
        if (kind == Kind::kEstop) act.raise_estop = true;
        if (kind == Kind::kStuck) act.stuck_axis = a.spec.axis;
        if (kind == Kind::kShort) act.short_axis = a.spec.axis;
        if (kind == Kind::kNoise) act.slot_noise.emplace_back(a.spec.slot, a.spec.noise_nt);
        if (kind == Kind::kSilence) act.silenced.push_back(a.spec.slot);
        if (kind == Kind::kIgnore) act.ignore_pulses = true;
      }
      continue;
    }
    if (request < a.first || request - a.first >= a.spec.count) continue;
    switch (kind) {
      case Kind::kDelay:
        act.delay += a.spec.delay;
        break;
      case Kind::kDrop:
        act.drop = true;
        break;
      case Kind::kException:
        act.exception = true;
        break;
      case Kind::kClose:
        act.close = true;
        break;
      default:
        break;
    }
  }
  return act;
}

}  // namespace sim
}  // namespace rig::drivers
