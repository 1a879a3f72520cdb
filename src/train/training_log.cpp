#include "listereo/train/training_log.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/util/atomic_file.h"
#include "listereo/util/image_file.h"
#include "listereo/util/plot.h"

namespace listereo::train {
namespace {

namespace fs = std::filesystem;

// The last column of each was added for #34 (validity head, sky share); logs written before lack it and still load.
constexpr const char* kTrainHeaderBefore = "step,epoch,learning_rate,total,depth,photometric,smooth,samples_per_s,elapsed_s";
constexpr const char* kTrainHeader =
    "step,epoch,learning_rate,total,depth,photometric,smooth,samples_per_s,elapsed_s,validity";
constexpr const char* kValHeaderBefore =
    "step,epoch,method,protocol,frames,rmse_mm,mae_mm,irmse_km,imae_km,abs_rel,delta1,coverage";
constexpr const char* kValHeader =
    "step,epoch,method,protocol,frames,rmse_mm,mae_mm,irmse_km,imae_km,abs_rel,delta1,coverage,no_surface_below_30m";

std::vector<std::vector<std::string>> readCsv(const std::string& path, const char* header, const char* before) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string line;
  if (!std::getline(in, line) || (line != header && line != before))
    throw std::runtime_error(path + ": not a listereo training log (header '" + line + "')");
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

double number(const std::vector<std::string>& row, std::size_t i, const std::string& path) {
  try {
    return std::stod(row.at(i));
  } catch (const std::exception&) {
    throw std::runtime_error(path + ": bad number in column " + std::to_string(i + 1));
  }
}

// A stream over `fd` (which it then owns), or an error naming `path`.
std::FILE* openLog(int fd, const std::string& path, const char* mode) {
  std::FILE* f = fd >= 0 ? ::fdopen(fd, mode) : nullptr;
  if (!f) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
  }
  return f;
}

void writeTrainRow(std::FILE* f, const StepRecord& r) {
  std::fprintf(f, "%lld,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.4g,%.2f,%.9g\n", static_cast<long long>(r.step), r.epoch,
               r.learning_rate, r.total, r.depth, r.photometric, r.smooth, r.samples_per_s, r.elapsed_s, r.validity);
}

void writeValRow(std::FILE* f, const ValidationRecord& r) {
  const DepthMetrics& m = r.metrics;
  std::fprintf(f, "%lld,%d,%s,%s,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", static_cast<long long>(r.step), r.epoch,
               r.method.c_str(), r.protocol.c_str(), r.frames, m.rmse_mm, m.mae_mm, m.irmse_km, m.imae_km, m.abs_rel,
               m.delta1, m.coverage, r.no_surface_below_30m);
}

// Rewrites a log with the kept rows through an AtomicFile (a crash leaves the old or the new file, a
// planted link is not followed) and returns the new file open for appending.
template <class Record, class Write>
std::FILE* rewrite(const std::string& path, const char* header, const std::vector<Record>& rows, Write write) {
  util::AtomicFile file(path);
  std::FILE* f = openLog(::dup(file.descriptor()), file.temporaryPath(), "w");
  std::fprintf(f, "%s\n", header);
  for (const auto& r : rows) write(f, r);
  const bool failed = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || failed)
    throw util::FileWriteError("cannot write " + path + ": writing " + file.temporaryPath() + " failed: " +
                               std::strerror(errno) + "; " + path + " is unchanged");
  return openLog(file.commitKeepingOpen(), path, "a");
}

// Mean of the last `window` values at each point: per-step losses are noisy.
std::vector<double> movingAverage(const std::vector<double>& v, std::size_t window) {
  std::vector<double> out(v.size());
  double sum = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= window) sum -= v[i - window];
    out[i] = sum / static_cast<double>(std::min(i + 1, window));
  }
  return out;
}

}  // namespace

TrainingLog::TrainingLog(const std::string& dir, std::int64_t keep_until_step) : dir_(dir) {
  fs::create_directories(dir);
  if (keep_until_step >= 0 && fs::exists(trainLogPath())) {
    for (const auto& r : readSteps(trainLogPath()))
      if (r.step <= keep_until_step) steps_.push_back(r);
    if (fs::exists(valLogPath()))
      for (const auto& r : readValidations(valLogPath()))
        if (r.step <= keep_until_step) validations_.push_back(r);
  }
  train_ = rewrite(trainLogPath(), kTrainHeader, steps_, writeTrainRow);
  try {
    val_ = rewrite(valLogPath(), kValHeader, validations_, writeValRow);
  } catch (...) {
    std::fclose(train_);  // the destructor does not run for a constructor that throws
    throw;
  }
}

TrainingLog::~TrainingLog() {
  if (train_) std::fclose(train_);
  if (val_) std::fclose(val_);
}

void TrainingLog::add(const StepRecord& r) {
  steps_.push_back(r);
  writeTrainRow(train_, r);
  std::fflush(train_);
}

void TrainingLog::add(const ValidationRecord& r) {
  validations_.push_back(r);
  writeValRow(val_, r);
  std::fflush(val_);
}

std::vector<StepRecord> TrainingLog::readSteps(const std::string& path) {
  std::vector<StepRecord> out;
  for (const auto& row : readCsv(path, kTrainHeader, kTrainHeaderBefore)) {
    if (row.size() != 9 && row.size() != 10)
      throw std::runtime_error(path + ": a row has " + std::to_string(row.size()) + " columns, not 10 (or 9)");
    StepRecord r;
    r.step = static_cast<std::int64_t>(number(row, 0, path));
    r.epoch = static_cast<int>(number(row, 1, path));
    r.learning_rate = number(row, 2, path);
    r.total = number(row, 3, path);
    r.depth = number(row, 4, path);
    r.photometric = number(row, 5, path);
    r.smooth = number(row, 6, path);
    r.samples_per_s = number(row, 7, path);
    r.elapsed_s = number(row, 8, path);
    if (row.size() > 9) r.validity = number(row, 9, path);
    out.push_back(r);
  }
  return out;
}

std::vector<ValidationRecord> TrainingLog::readValidations(const std::string& path) {
  std::vector<ValidationRecord> out;
  for (const auto& row : readCsv(path, kValHeader, kValHeaderBefore)) {
    if (row.size() != 12 && row.size() != 13)
      throw std::runtime_error(path + ": a row has " + std::to_string(row.size()) + " columns, not 13 (or 12)");
    ValidationRecord r;
    r.step = static_cast<std::int64_t>(number(row, 0, path));
    r.epoch = static_cast<int>(number(row, 1, path));
    r.method = row[2];
    r.protocol = row[3];
    r.frames = static_cast<std::size_t>(number(row, 4, path));
    r.metrics.rmse_mm = number(row, 5, path);
    r.metrics.mae_mm = number(row, 6, path);
    r.metrics.irmse_km = number(row, 7, path);
    r.metrics.imae_km = number(row, 8, path);
    r.metrics.abs_rel = number(row, 9, path);
    r.metrics.delta1 = number(row, 10, path);
    r.metrics.coverage = number(row, 11, path);
    if (row.size() > 12) r.no_surface_below_30m = number(row, 12, path);
    out.push_back(r);
  }
  return out;
}

void TrainingLog::writePlot(const std::string& path) const {
  std::vector<double> step, total, depth, photometric, smooth;
  for (const auto& r : steps_) {
    step.push_back(static_cast<double>(r.step));
    total.push_back(r.total);
    depth.push_back(r.depth);
    photometric.push_back(r.photometric);
    smooth.push_back(r.smooth);
  }
  const std::size_t window = std::max<std::size_t>(1, steps_.size() / 25);
  const cv::Size panel(640, 400);
  const auto termPanel = [&](const std::string& name, const std::vector<double>& y) {
    util::PlotOptions o;
    o.title = name;
    o.x_label = "step";
    o.y_label = "loss";
    o.size = panel;
    std::vector<util::PlotSeries> series{{"per step", step, y}};
    if (window > 1) series.push_back({"mean of " + std::to_string(window), step, movingAverage(y, window)});
    return util::renderLinePlot(series, o);
  };
  const auto valPanel = [&](const std::string& title, const std::string& y_label, double DepthMetrics::*metric) {
    std::map<std::string, util::PlotSeries> by_method;
    std::string protocol;
    for (const auto& v : validations_) {
      protocol = v.protocol;
      util::PlotSeries& s = by_method[v.method];
      s.label = v.method;
      s.x.push_back(v.epoch);
      s.y.push_back(v.metrics.*metric);
    }
    if (by_method.empty()) {
      cv::Mat blank(panel, CV_8UC3, cv::Scalar(255, 255, 255));
      cv::putText(blank, title + ": no validation yet", {30, panel.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.6,
                  {90, 90, 90}, 1, cv::LINE_AA);
      return blank;
    }
    std::vector<util::PlotSeries> series;
    for (auto& kv : by_method) series.push_back(kv.second);
    util::PlotOptions o;
    o.title = title + " (" + protocol + ")";
    o.x_label = "epoch";
    o.y_label = y_label;
    o.size = panel;
    return util::renderLinePlot(series, o);
  };

  cv::Mat top, bottom, all;
  cv::hconcat(std::vector<cv::Mat>{termPanel("total loss", total), termPanel("L_depth [m]", depth),
                                   termPanel("L_photometric", photometric)},
              top);
  cv::hconcat(std::vector<cv::Mat>{termPanel("L_smooth", smooth),
                                   valPanel("validation RMSE", "RMSE [mm]", &DepthMetrics::rmse_mm),
                                   valPanel("validation MAE", "MAE [mm]", &DepthMetrics::mae_mm)},
              bottom);
  cv::vconcat(top, bottom, all);
  util::writeImageFile(path, all);
}

}  // namespace listereo::train
