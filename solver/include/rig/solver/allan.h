// The noise of a sensor at rest (issue 27): the Allan deviation of its samples, and the noise
// model `rig validate` predicts from (prediction.h SampleNoise).
#pragma once

#include <span>
#include <vector>

namespace rig::solver {

// The overlapping Allan deviation at an averaging length of `samples`: the RMS difference of
// consecutive means of that many samples, over sqrt(2). For white noise of sigma s it is
// s / sqrt(samples); a drift makes it rise again at long lengths.
struct AllanPoint {
  int samples = 1;
  double deviation = 0;
};
// At 1, 2, 4, ... samples, up to a third of the sequence (so that each has at least two
// differences of independent means). Empty below 3 samples.
std::vector<AllanPoint> allan_deviation(std::span<const double> samples);

// One axis' noise model from its curve: white, the deviation at one sample (a white sigma);
// floor, the curve's minimum where it turns up again before the longest length measured (0
// when it is still falling there: averaging as long as was measured still helps), and where.
struct AxisNoise {
  double white = 0;
  double floor = 0;
  int floor_samples = 0;  // the averaging length of the minimum; 0 without a floor
};
AxisNoise axis_noise(const std::vector<AllanPoint>& curve);

}  // namespace rig::solver
