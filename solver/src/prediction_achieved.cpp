#include <stdexcept>

#include "rig/solver/prediction.h"

namespace rig::solver {

std::vector<StdErrorComparison> compare_std_errors(const Prediction& prediction, Model fitted,
                                                   const std::vector<Parameter>& achieved) {
  if (prediction.model != fitted)
    throw std::invalid_argument("a " + std::string(to_string(prediction.model)) +
                                " prediction cannot be compared with a " +
                                std::string(to_string(fitted)) + " fit");
  std::vector<StdErrorComparison> out;
  for (const Parameter& fit : achieved)
    for (const Parameter& predicted : prediction.parameters)
      if (predicted.name == fit.name) out.push_back({fit.name, predicted.std_error, fit.std_error});
  return out;
}

}  // namespace rig::solver
