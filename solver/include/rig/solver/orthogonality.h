// The sensor's own non-orthogonality from plane scans: the paper's eqs. 1-4.
//
// Measurement model (the same as the simulator's, drivers/src/sim/truth.cpp): a reading is
//   m = diag(s) C f + o,
// f the field in an orthonormal frame fixed to the sensor, C the direction-cosine matrix of
// eq. 4 (row i: unit direction of sensor axis i in that frame), s the scale factors (positive)
// and o the offsets. So channel i reads m_i = s_i (c_i . f) + o_i.
//
// Plane scan about axis k: the table turns the sensor about the frame's axis k by phi while the
// lab field B stays fixed, so f(phi) turns about k by -phi (or +phi: the sense does not matter,
// see below). The component of f along k is constant; the part in the plane normal to k has a
// constant length H_k and turns with phi. Hence every channel is a sinusoid in phi (eqs. 1-3):
//   m_i(phi) = a0 + a cos(phi) + b sin(phi) = a0 + A_i cos(phi - theta_i),
//   A_i = hypot(a, b) = s_i H_k |P_k c_i|,  theta_i = atan2(b, a) = psi +- azimuth of P_k c_i,
// P_k the projection onto the plane normal to k and psi the field's azimuth at phi = 0. The
// phase difference of channels i and j is therefore exactly the angle between the projections
// of sensor axes i and j onto the scan plane, whatever B, s and o are: 90 degrees for
// orthogonal axes (eqs. 1-3 are written for that case: one channel is the other's sine). The
// sign of the difference only says which way the table turned, so the code uses |theta_i -
// theta_j| (wrapped to [0, 180]) and needs no rotation sense. It does need s_i > 0: a channel
// wired backwards adds 180 degrees to its phase, which looks like the other sense, and reverses
// the sign of its angles without any sign in the data.
//
// Convention for C (duplicated from rig::drivers::non_orthogonality_from_angles in
// drivers/include/rig/drivers/magnetic_truth.h, which solver must not depend on): the x axis
// is the frame's x; the y axis lies in the frame's xy plane, leaning by a toward x; the z axis
// leans by b toward x and by c toward y:
//   C = [ 1      0                      0
//         sin a  cos a                  0
//         sin b  sin c  sqrt(1 - sin^2 b - sin^2 c) ].
// With these rows, and the scans about the frame's axes (z: normal to the sensor's xy plane;
// x: along the sensor's x axis; y: normal to both), the phase differences are exactly
//   scan about z, channels x, y: 90 - a                   (angle between (1, 0) and (sin a, cos a))
//   scan about y, channels x, z: 90 - atan(sin b / n)     (n = sqrt(1 - sin^2 b - sin^2 c))
//   scan about x, channels y, z: 90 - atan(sin c / n)
// so with d_k = 90 - |theta_i - theta_j| in the scan about k: a = d_z, and from
// tan d_y = sin b / n, tan d_x = sin c / n and sin^2 b + sin^2 c + n^2 = 1,
//   n = 1 / sqrt(1 + tan^2 d_x + tan^2 d_y), sin b = n tan d_y, sin c = n tan d_x.
// For small angles b ~ d_y and c ~ d_x. A positive angle means the two axes make less than 90
// degrees. The channel along the rotation axis is fitted and reported but not used.
//
// Uncertainties: each sinusoid's covariance is the residual variance RSS / (n - 3) times
// (X^T X)^-1 (from the QR factor); amplitude and phase errors follow to first order. The
// channels' noise is taken as independent, so var(d_k) = var(theta_i) + var(theta_j), and the
// errors of d_x, d_y are carried through the exact map above to b and c by its Jacobian.
//
// Not modelled: a scan axis that is not the frame's axis (mounting error) enters the angles at
// first order; hysteresis is only reported (forward and backward samples are fitted together).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "rig/solver/data_error.h"
#include "rig/solver/reading.h"

namespace rig::solver {

struct ScanSample {
  double angle_deg = 0;  // table angle phi about the scan axis
  Vec3 measured_nT = Vec3::Zero();
  bool backward = false;  // taken on the return pass
};

struct PlaneScan {
  // 'x', 'y' or 'z': the sensor axis the table turned about, the other table axes at zero.
  char rotation_axis = 'z';
  std::vector<ScanSample> samples;
};

// One channel of one scan fitted to a0 + a cos(phi) + b sin(phi) (eqs. 1-3).
struct SinusoidFit {
  double offset_nT = 0;     // a0
  double amplitude_nT = 0;  // A_i = hypot(a, b)
  double phase_deg = 0;     // theta_i = atan2(b, a), in (-180, 180]
  double amplitude_std_error_nT = 0;
  double phase_std_error_deg = 0;
  double rms_residual_nT = 0;  // sqrt(RSS / n)
  int n = 0;
};

// Forward against backward pass at the same angles (angles within kHysteresisAngleTolDeg).
struct Hysteresis {
  int pairs = 0;                   // 0 when the scan has no backward pass
  Vec3 max_abs_nT = Vec3::Zero();  // per channel, max |m_backward - m_forward|
  Vec3 rms_nT = Vec3::Zero();      // per channel
  double max_abs_all_nT = 0;       // over all channels
  double rms_all_nT = 0;
};

struct ScanFit {
  char rotation_axis = 'z';
  std::array<SinusoidFit, 3> channels;  // x, y, z channels
  int distinct_angles = 0;
  double largest_gap_deg = 0;  // largest circular gap between sampled angles
  Hysteresis hysteresis;
};

struct OrthogonalityResult {
  Mat3 C = Mat3::Identity();       // eq. 4, rows unit vectors, convention above
  Vec3 angles_deg = Vec3::Zero();  // (a, b, c) as above
  Vec3 angle_std_error_deg = Vec3::Zero();
  // Angles between the sensor's axes from C: (x-y, x-z, y-z), degrees.
  Vec3 axis_angles_deg{90, 90, 90};
  std::vector<ScanFit> scans;  // ordered x, y, z
  std::vector<std::string> warnings;
};

inline constexpr double kHysteresisAngleTolDeg = 0.05;
// Refusal thresholds, documented where they are tested (orthogonality.cpp).
inline constexpr int kMinDistinctAngles = 8;
inline constexpr double kMaxAngleGapDeg = 180.0;

// Linear least squares (Householder QR) of values against a0 + a cos(phi) + b sin(phi).
// Throws DataError with fewer than 4 samples.
SinusoidFit fit_sinusoid(const std::vector<double>& angles_deg,
                         const std::vector<double>& values_nT);

// Pairs each backward sample with the forward sample nearest in angle (mod 360).
Hysteresis scan_hysteresis(const PlaneScan& scan);

// C from one scan about each of x, y and z. Throws DataError when the scans cannot determine
// it: an axis missing or scanned twice, fewer than kMinDistinctAngles distinct angles, a gap
// over kMaxAngleGapDeg, or amplitudes too small for a phase (field near the rotation axis).
OrthogonalityResult fit_orthogonality(const std::vector<PlaneScan>& scans);

}  // namespace rig::solver
