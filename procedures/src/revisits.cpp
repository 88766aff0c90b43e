// Revisits of one attitude (revisits.h).
#include "rig/procedures/revisits.h"

#include <charconv>

#include "revisit_plan.h"

namespace rig::procedures {

std::string revisit_label(std::string_view label, int k) {
  return std::string(label) + std::string(kRevisitMark) + std::to_string(k);
}

std::optional<RevisitLabel> parse_revisit_label(std::string_view label) {
  const auto mark = label.rfind(kRevisitMark);
  if (mark == std::string_view::npos || mark == 0) return std::nullopt;
  const char* digits = label.data() + mark + kRevisitMark.size();
  const char* end = label.data() + label.size();
  RevisitLabel out;
  const auto [after, error] = std::from_chars(digits, end, out.k);
  if (error != std::errc{} || after == digits || out.k < 1) return std::nullopt;
  if (after != end && *after != '@') return std::nullopt;  // only a temperature point's suffix
  out.of = std::string(label.substr(0, mark)) + std::string(after, end);
  return out;
}

std::vector<PlannedAttitude> with_revisits(const std::vector<PlannedAttitude>& ordered,
                                           const PlannedAttitude& revisit, int every) {
  std::vector<PlannedAttitude> out;
  if (ordered.empty() || every < 1) return ordered;
  int k = 0;
  const auto visit = [&] {
    PlannedAttitude r = revisit;
    r.label = revisit_label(revisit.label, ++k);
    out.push_back(std::move(r));
  };
  if (ordered.front().label != revisit.label) visit();
  for (std::size_t i = 0; i < ordered.size(); ++i) {
    out.push_back(ordered[i]);
    if ((i + 1) % static_cast<std::size_t>(every) == 0) visit();
  }
  // The last visit closes the phase: the readings after the one before it need an end.
  if (!parse_revisit_label(out.back().label) && out.back().label != revisit.label) visit();
  return out;
}

}  // namespace rig::procedures

namespace rig::procedures::internal {

std::optional<PlannedAttitude> revisit_attitude(const Procedure& procedure,
                                                const std::vector<PlannedAttitude>& attitudes,
                                                Problems& errors) {
  if (!procedure.revisits || procedure.revisits->every < 1 || attitudes.empty())
    return std::nullopt;
  const Revisits& r = *procedure.revisits;
  bool clash = false;
  for (const PlannedAttitude& a : attitudes) {
    if (!parse_revisit_label(a.label)) continue;
    errors.add(a.line, "attitude '" + a.label + "': with [drift] revisit_every, a label may not " +
                           "end in '" + std::string(kRevisitMark) +
                           "N' (the revisits' steps are labelled so)");
    clash = true;
  }
  if (clash) return std::nullopt;
  if (!r.label) return attitudes.front();
  for (const PlannedAttitude& a : attitudes)
    if (a.label == *r.label) return a;
  const int line = procedure.line_of("drift.revisit");
  errors.add(line ? line : r.line, "'drift.revisit' names attitude '" + *r.label +
                                       "', which the procedure does not have");
  return std::nullopt;
}

RevisitSummary summarise_revisits(const PlannedAttitude& revisit, const Procedure& procedure,
                                  const std::vector<PhasePlan>& phases) {
  RevisitSummary out{revisit.label, procedure.revisits->every, 0, {}};
  for (const PhasePlan& phase : phases) {
    for (const PlanStep& step : phase.steps) {
      if (!parse_revisit_label(step.target.label)) continue;
      ++out.visits;
      out.time += step.estimate;
    }
  }
  return out;
}

}  // namespace rig::procedures::internal
