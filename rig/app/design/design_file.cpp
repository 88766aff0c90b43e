#include "design_file.h"

#include <chrono>
#include <cstdio>
#include <sstream>

namespace rig::app::internal {

namespace {

std::string format(const char* pattern, double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

// A TOML basic string: the name is the user's text.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += format("\\u%04x", static_cast<unsigned char>(c));
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string seconds(std::chrono::milliseconds ms) {
  return format("%g", std::chrono::duration<double>(ms).count());
}

}  // namespace

std::string design_body(const procedures::Procedure& p) {
  std::ostringstream out;
  out << "name = " << quoted(p.name) << "\nordering = \"shortest-time\"\n";
  if (p.phase_order == procedures::PhaseOrder::kPerAttitude) out << "order = \"per-attitude\"\n";
  for (const procedures::Phase& phase : p.phases) {
    out << "\n[[phase]]\nname = " << quoted(phase.name) << '\n';
    for (const auto& [output, on] : phase.fixture_outputs)
      out << "fixture = { " << output << " = " << (on ? "true" : "false") << " }\n";
  }
  const procedures::SamplingRule& s = p.sampling;
  out << "\n[sampling]\nsamples = " << s.samples_per_attitude
      << "\nrate_hz = " << format("%g", s.rate_hz) << "\nsettle_s = " << seconds(s.settle_time)
      << "\nsettle_timeout_s = " << seconds(s.settle_timeout);
  if (s.max_stddev_nT) out << "\nmax_stddev_nT = " << format("%g", *s.max_stddev_nT);
  out << "\nretries = " << s.retries << '\n';
  for (const procedures::PlannedAttitude& a : p.attitudes) {
    out << "\n[[attitude]]\nlabel = " << quoted(a.label)
        << "\nphi = " << format("%.2f", a.attitude.phi_deg)
        << "\ngamma = " << format("%.2f", a.attitude.gamma_deg)
        << "\ntheta = " << format("%.2f", a.attitude.theta_deg) << '\n';
    if (a.set == solver::ReadingSet::kTest) out << "set = \"test\"\n";
  }
  out << "\n[fit]\nmodel = \"" << solver::to_string(p.fit.model) << "\"\n";
  return out.str();
}

std::string design_header(const DesignChoice& choice, const procedures::Design& design,
                          const PredictedUncertainty& predicted,
                          const std::string& software_version) {
  std::ostringstream out;
  out << "# Designed by `rig design` (rig " << software_version << ") for rig '"
      << design.plan.profile_name << "': model " << choice.model << ", "
      << (choice.minutes ? "within " + format("%g", *choice.minutes) + " minutes"
                         : "target " + choice.target)
      << ", " << choice.test_attitudes << " test attitudes.\n"
      << "# Search: " << design.candidates
      << " candidate attitudes inside the limits, a Fedorov exchange on the model's information\n"
      << "# matrix for each number of fit attitudes, each planned (shortest-time order) with the\n"
      << "# fewest samples that meet the target; tried (fit attitudes: samples, rig time, worst "
         "b,\n"
      << "# worst matrix entry):\n";
  for (const procedures::DesignTrial& t : design.trials) {
    out << "#   " << t.fit_attitudes << ": ";
    if (t.samples == 0) {
      out << "cannot\n";
      continue;
    }
    out << t.samples << " samples, " << procedures::format_duration(t.total_s) << ", "
        << format("%.3f", t.worst_offset_nT) << " nT, " << format("%.1f", t.worst_matrix_ppm)
        << " ppm\n";
  }
  out << "# Phase order: " << design.order_reason << ".\n";
  out << "# Predicted standard errors (" << predicted.basis << "):\n";
  for (const char* unit : {"nT", "ppm", "arcsec"}) {
    std::string line;
    for (const PredictedFigure& f : predicted.figures)
      if (f.unit == unit)
        line += (line.empty() ? "" : ", ") + f.name + " " + format("%.3f", f.std_error);
    if (!line.empty()) out << "#   " << unit << ": " << line << '\n';
  }
  if (predicted.test_after_rms_nT)
    out << "#   test after RMS " << format("%.2f", *predicted.test_after_rms_nT) << " nT\n";
  out << "#   rig time " << procedures::format_duration(design.plan.total.total_s())
      << "; `rig validate` on this file prints the same.\n";
  return out.str();
}

}  // namespace rig::app::internal
