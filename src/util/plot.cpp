#include "listereo/util/plot.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/util/image_file.h"

namespace listereo::util {
namespace {

const cv::Scalar kPalette[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};
constexpr int kLeft = 90, kRight = 200, kTop = 40, kBottom = 60;  // margins [px]; legend on the right
constexpr auto kFont = cv::FONT_HERSHEY_SIMPLEX;

std::string label(double v) {
  std::ostringstream s;
  if (std::abs(v) >= 1000) s << std::fixed << std::setprecision(0);
  else s << std::setprecision(3);
  s << v;
  return s.str();
}

// Tick positions (in log10 units) for a log axis: the decades, and 2x / 5x when few decades show.
std::vector<double> logTicks(double lo, double hi) {
  std::vector<double> t;
  const bool fine = hi - lo < 2.5;
  for (double d = std::floor(lo); d <= std::ceil(hi); ++d)
    for (double m : {1.0, 2.0, 5.0}) {
      if (m != 1.0 && !fine) continue;
      const double v = d + std::log10(m);
      if (v >= lo - 1e-9 && v <= hi + 1e-9) t.push_back(v);
    }
  return t;
}

// About five round tick values covering [lo, hi].
std::vector<double> niceTicks(double lo, double hi) {
  const double raw = (hi - lo) / 5;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  const double step = mag * (raw / mag < 1.5 ? 1 : raw / mag < 3.5 ? 2 : raw / mag < 7.5 ? 5 : 10);
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) t.push_back(v);
  return t;
}

}  // namespace

cv::Mat renderLinePlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("renderLinePlot: series " + s.label + " has x/y of different length");
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if (o.log_x && s.x[i] <= 0) throw std::invalid_argument("renderLinePlot: log x axis needs x > 0");
      const double x = o.log_x ? std::log10(s.x[i]) : s.x[i];
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  }
  if (!(x0 <= x1)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // nothing to draw: empty axes
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 = std::min(y0 - pad, y0 >= 0 ? 0.0 : y0 - pad), y1 += pad;  // errors: start the axis at 0

  cv::Mat img(o.size, CV_8UC3, cv::Scalar::all(255));
  const cv::Rect area(kLeft, kTop, o.size.width - kLeft - kRight, o.size.height - kTop - kBottom);
  auto px = [&](double x, double y) {
    const double xv = o.log_x ? std::log10(x) : x;
    return cv::Point(static_cast<int>(area.x + (xv - x0) / (x1 - x0) * area.width),
                     static_cast<int>(area.y + area.height - (y - y0) / (y1 - y0) * area.height));
  };
  cv::rectangle(img, area, cv::Scalar::all(0), 1);
  for (double t : niceTicks(y0, y1)) {
    const int y = px(o.log_x ? std::pow(10, x0) : x0, t).y;
    cv::line(img, {area.x, y}, {area.x + area.width, y}, cv::Scalar::all(225), 1);
    cv::putText(img, label(t), {8, y + 5}, kFont, 0.45, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  for (double t : o.log_x ? logTicks(x0, x1) : niceTicks(x0, x1)) {
    const double xv = o.log_x ? std::pow(10, t) : t;
    const int x = px(xv, y0).x;
    cv::line(img, {x, area.y + area.height}, {x, area.y + area.height + 5}, cv::Scalar::all(0), 1);
    cv::putText(img, label(xv), {x - 15, area.y + area.height + 22}, kFont, 0.45, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  // The title starts right of the y-axis label, which sits in the same band above the plot area.
  int baseline = 0;
  const int y_label_end = 8 + cv::getTextSize(o.y_label, kFont, 0.5, 1, &baseline).width;
  cv::putText(img, o.title, {std::max(kLeft, y_label_end + 16), 25}, kFont, 0.6, cv::Scalar::all(0), 1, cv::LINE_AA);
  cv::putText(img, o.x_label, {area.x + area.width / 2 - 60, o.size.height - 12}, kFont, 0.5, cv::Scalar::all(0), 1,
              cv::LINE_AA);
  cv::putText(img, o.y_label, {8, kTop - 8}, kFont, 0.5, cv::Scalar::all(0), 1, cv::LINE_AA);

  for (std::size_t k = 0; k < series.size(); ++k) {
    const cv::Scalar colour = kPalette[k % (sizeof kPalette / sizeof kPalette[0])];
    const auto& s = series[k];
    cv::Point prev;
    bool have_prev = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        have_prev = false;
        continue;
      }
      const cv::Point p = px(s.x[i], s.y[i]);
      if (have_prev) cv::line(img, prev, p, colour, 2, cv::LINE_AA);
      if (s.x.size() <= 40) cv::circle(img, p, 3, colour, cv::FILLED, cv::LINE_AA);
      prev = p, have_prev = true;
    }
    const int ly = kTop + 20 + 22 * static_cast<int>(k);
    cv::line(img, {o.size.width - kRight + 15, ly}, {o.size.width - kRight + 40, ly}, colour, 3);
    cv::putText(img, s.label, {o.size.width - kRight + 46, ly + 5}, kFont, 0.45, cv::Scalar::all(0), 1, cv::LINE_AA);
  }
  return img;
}

void writeLinePlot(const std::string& path, const std::vector<PlotSeries>& series, const PlotOptions& options) {
  writeImageFile(path, renderLinePlot(series, options));
}

}  // namespace listereo::util
