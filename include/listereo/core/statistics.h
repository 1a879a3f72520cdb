#pragma once
/// @file Order statistics of timing samples (benchmarks, latency probes, evaluation reports).

#include <vector>

namespace listereo {

/// The q-quantile, q in [0, 1], linearly interpolated between order statistics (q = 0.5: the
/// median, 0 and 1: min and max). NaN for no samples.
double percentile(std::vector<double> samples, double q);

}  // namespace listereo
