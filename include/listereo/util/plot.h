#pragma once
/// @file Line plots to PNG with OpenCV only (training curves, RMSE-vs-LoS, error-vs-range), so
/// reports need no Python or gnuplot on the vehicle.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace listereo::util {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  ///< same length; non-finite points are skipped
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_x = false;  ///< logarithmic x axis (LoS from 0.01 to 1); x must be > 0
  cv::Size size{900, 540};
};

/// @return CV_8UC3 BGR image with axes, ticks, one coloured line (with markers) per series and a legend.
/// @throws std::invalid_argument for series whose x and y differ in length, or log_x with x <= 0.
cv::Mat renderLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& options);

/// renderLinePlot written as PNG. @throws std::runtime_error when the file cannot be written.
void writeLinePlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace listereo::util
