#pragma once
/// @file The evaluation report folder: summary.md (tables), summary.json, frames.csv (one row per
/// frame, method and LoS), PNG plots (RMSE vs LoS, RMSE per distance bin) and, for the first
/// frames, the input, each method's colourized depth and its error map side by side.

#include <map>
#include <string>

#include "listereo/eval/evaluator.h"

namespace listereo::eval {

/// @param source what was evaluated (bag path, folder, "synthetic seed 3"), printed in the report
/// @throws std::runtime_error when the folder or a file cannot be written.
void writeReport(const std::string& dir, const Evaluator& evaluator, const std::string& source);

}  // namespace listereo::eval
