// The parts of the text report that only some fits have: the plane scans, the lab field and
// frame of the attitude model, and the composed correction.
#include "report_sections.h"

#include <cmath>

#include "output.h"
#include "rig/app/common/text_escape.h"
#include "table.h"

namespace rig::cli {
namespace {

using solver::Vec3;

std::string vec_text(const Vec3& v, int decimals) {
  return "[" + fixed(v.x(), decimals) + "  " + fixed(v.y(), decimals) + "  " +
         fixed(v.z(), decimals) + "]";
}

// 0.0123 deg -> "0.0123 deg (0.74')"
std::string degrees_and_minutes(double deg, int decimals) {
  return fixed(deg, decimals) + " deg (" + fixed(60 * deg, 2) + "')";
}

void print_angles(std::ostream& out, const solver::OrthogonalityResult& o) {
  out << "Non-orthogonality angles (positive: the two axes make less than 90 deg)\n";
  Table table({"angle", "between", "value", "std error"});
  const char* names[] = {"a", "b", "c"};
  const char* between[] = {"y toward x", "z toward x", "z toward y"};
  for (int i = 0; i < 3; ++i)
    table.add({names[i], between[i], degrees_and_minutes(o.angles_deg(i), 4),
               degrees_and_minutes(o.angle_std_error_deg(i), 4)});
  table.print(out);
  out << "Angles between the sensor's axes: x-y " << fixed(o.axis_angles_deg(0), 4) << ", x-z "
      << fixed(o.axis_angles_deg(1), 4) << ", y-z " << fixed(o.axis_angles_deg(2), 4) << " deg\n\n";
}

void print_scans(std::ostream& out, const solver::OrthogonalityResult& o) {
  out << "Plane scans: each channel fitted to a0 + A cos(phi - theta) (eqs. 1-3)\n";
  Table table({"scan", "channel", "n", "a0 nT", "A nT", "+-", "theta deg", "+-", "rms nT"});
  const char* channels[] = {"x", "y", "z"};
  for (const auto& scan : o.scans) {
    for (int c = 0; c < 3; ++c) {
      const auto& s = scan.channels[static_cast<std::size_t>(c)];
      table.add({std::string("about ") + scan.rotation_axis, channels[c], std::to_string(s.n),
                 fixed(s.offset_nT, 1), fixed(s.amplitude_nT, 1),
                 fixed(s.amplitude_std_error_nT, 2), fixed(s.phase_deg, 4),
                 fixed(s.phase_std_error_deg, 4), fixed(s.rms_residual_nT, 2)});
    }
  }
  table.print(out);
  out << '\n';
  out << "Hysteresis, return pass against forward pass at the same angle\n";
  Table hysteresis({"scan", "pairs", "max |dB| nT", "rms nT", "per channel rms nT"});
  for (const auto& scan : o.scans) {
    const auto& h = scan.hysteresis;
    hysteresis.add({std::string("about ") + scan.rotation_axis, std::to_string(h.pairs),
                    h.pairs ? fixed(h.max_abs_all_nT, 2) : "-",
                    h.pairs ? fixed(h.rms_all_nT, 2) : "-", h.pairs ? vec_text(h.rms_nT, 2) : "-"});
  }
  hysteresis.print(out);
  out << '\n';
}

}  // namespace

void print_matrix(std::ostream& out, const std::string& name, const solver::Mat3& m, int decimals) {
  for (int r = 0; r < 3; ++r) {
    out << (r == 1 ? "  " + name + " = " : std::string(name.size() + 5, ' ')) << "[";
    for (int c = 0; c < 3; ++c)
      out << (c ? "  " : "") << (m(r, c) < 0 ? "" : " ") << fixed(m(r, c), decimals);
    out << "]\n";
  }
}

void print_vector(std::ostream& out, const std::string& name, const solver::Vec3& v, int decimals) {
  out << "  " << name << " = [" << fixed(v.x(), decimals) << "  " << fixed(v.y(), decimals) << "  "
      << fixed(v.z(), decimals) << "] nT\n";
}

void print_orthogonality(std::ostream& out, const solver::FitResult& r) {
  if (!r.orthogonality) return;
  const auto& o = *r.orthogonality;
  out << "Sensor non-orthogonality from plane scans (paper eqs. 1-4)\n";
  print_matrix(out, "C", o.C, 8);
  out << '\n';
  print_angles(out, o);
  print_scans(out, o);
}

void print_lab_field(std::ostream& out, const solver::FitResult& r) {
  const auto* field = r.attitude ? &r.attitude->lab_field : nullptr;
  if (!field && r.lab_field_estimate) field = &r.lab_field_estimate->lab_field;
  if (!field) return;
  out << "Lab field (table frame) " << vec_text(field->field_nT, 1) << " nT, |B| "
      << fixed(field->field_nT.norm(), 1) << " nT, +- " << vec_text(field->std_error_nT, 1)
      << " (1 sigma), from " << app::terminal_text(field->source) << '\n';
  if (const auto& e = r.lab_field_estimate) {
    out << "  How well the attitudes explain the readings it came from: |R Fr - B| rms "
        << fixed(e->rms_residual_nT, 1) << " nT, max " << fixed(e->max_residual_nT, 1)
        << " nT, rms direction error " << fixed(e->rms_angle_deg, 3) << " deg over "
        << app::counted(e->n, "reading") << '\n';
  }
  if (r.attitude) {
    const auto& f = r.attitude->frame;
    out << "Kinematic chain " << r.attitude->chain << "; angle between the sensor's and the "
        << "table's frames " << degrees_and_minutes(f.angle_deg, 3) << " about "
        << vec_text(f.axis, 3) << '\n';
  }
  out << '\n';
}

void print_composition(std::ostream& out, const solver::FitResult& r) {
  if (!r.composition) return;
  const auto& c = *r.composition;
  out << "One correction for the deployed sensor: the sensor's own calibration ("
      << app::terminal_text(c.sensor_source) << ") after the carrier compensation\n"
      << "  F^ = M (Fm - b), M = M_s M_c, b = b_c + M_c^-1 b_s\n";
  print_matrix(out, "M", c.M, 6);
  print_vector(out, "b", c.b, 2);
  out << "Total-field error of each stage against |B|, nT\n";
  Table table({"stage", "set", "n", "min", "max", "mean", "rms", "max |e|"});
  for (const auto& stage : c.stages) {
    auto row = [&](const char* set, const solver::ErrorStats& e) {
      if (e.n == 0) return;
      table.add({stage.name, set, std::to_string(e.n), fixed(e.min, 1), fixed(e.max, 1),
                 fixed(e.mean, 1), fixed(e.rms, 1), fixed(e.max_abs, 1)});
    };
    row("fit", stage.fit);
    row("test", stage.test);
  }
  table.print(out);
  out << "  raw: |Fm| on the carrier; sensor: the reference readings after the sensor's own "
         "calibration;\n  carrier: the carrier removed, the sensor's errors kept; composed: "
         "both.\n\n";
}

}  // namespace rig::cli
