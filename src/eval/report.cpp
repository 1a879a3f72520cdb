#include "listereo/eval/report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/core/visualization.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/image_file.h"
#include "listereo/util/plot.h"

namespace fs = std::filesystem;

namespace listereo::eval {
namespace {

nlohmann::json toJson(const DepthMetrics& m) {
  return {{"rmse_mm", m.rmse_mm}, {"mae_mm", m.mae_mm}, {"bias_mm", m.bias_mm}, {"irmse_1_per_km", m.irmse_km},
          {"imae_1_per_km", m.imae_km}, {"abs_rel", m.abs_rel}, {"delta1", m.delta1},
          {"coverage", m.coverage}, {"pixels", m.pixels}};
}

// part / whole in JSON: null when whole is 0 (no no-surface pixel, no frame).
nlohmann::json ratio(std::size_t part, std::size_t whole) {
  if (whole == 0) return nullptr;
  return static_cast<double>(part) / static_cast<double>(whole);
}

nlohmann::json inventedGeometryJson(const MethodSummary& s) {
  const NoSurfaceCounts& n = s.no_surface;
  return {{"no_surface_frames", s.no_surface_frames},
          {"no_surface_pixels", n.pixels},
          {"no_surface_given_depth", ratio(n.finite, n.pixels)},
          {"no_surface_below_15m", ratio(n.below_15m, n.pixels)},
          {"no_surface_below_30m", ratio(n.below_30m, n.pixels)},
          {"unsupported_points_ahead", s.unsupported_points},
          {"unsupported_points_ahead_per_frame", ratio(s.unsupported_points, s.frames)}};
}

// A number, or null where it is NaN (a bin or threshold without pixels).
nlohmann::json numberOrNull(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

nlohmann::json reliabilityJson(const MethodSummary& s) {
  nlohmann::json j;
  j["tolerance"] = "|depth - target| < max(1 m, 5 % of the target)";
  for (const auto& b : s.reliability)
    j["bins"].push_back({{"confidence_min", b.lower}, {"confidence_max", b.upper}, {"pixels", b.pixels},
                         {"no_surface_pixels", b.no_surface},
                         {"mean_confidence", b.pixels ? nlohmann::json(b.confidence_sum / b.pixels) : nlohmann::json()},
                         {"observed_within_tolerance", ratio(b.within, b.pixels)}});
  for (const auto& t : s.reliability_thresholds)
    j["thresholds"].push_back({{"min_confidence", t.threshold}, {"kept", t.kept},
                               {"kept_share", numberOrNull(t.kept_share)},
                               {"kept_within_tolerance", numberOrNull(t.within_share)},
                               {"kept_rmse_mm", numberOrNull(t.rmse_mm)},
                               {"no_surface_kept_share", numberOrNull(t.no_surface_kept_share)}});
  return j;
}

// {candidate: mean weight} of one bin; null for a bin without scored pixels.
nlohmann::json weightsJson(const std::vector<std::string>& names, const std::vector<double>& means) {
  if (means.empty()) return nullptr;
  nlohmann::json w;
  for (std::size_t k = 0; k < names.size(); ++k) w[names[k]] = means[k];
  return w;
}

std::string binName(const DepthRange& b, const char* unit) {
  std::ostringstream s;
  if (std::isinf(b.max)) s << ">= " << b.min << " " << unit;
  else s << b.min << "-" << b.max << " " << unit;
  return s.str();
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void writeJson(const std::string& dir, const Evaluator& ev, const std::vector<MethodSummary>& summary,
               const std::string& source) {
  nlohmann::json j;
  j["source"] = source;
  j["frames"] = ev.frames();
  for (Protocol p : ev.protocols()) j["protocols"].push_back(protocolName(p));
  j["scoring"] = "KITTI devkit: invalid predictions filled by interpolateBackground; mean_strict: a miss is an error";
  j["pipeline"] = describe(ev.options().pipeline);
  j["los"] = ev.options().los;
  for (const auto& f : ev.frameInfos())
    j["frame_list"].push_back({{"source", f.source.name}, {"index", f.source.index}, {"stamp_ns", f.stamp_ns},
                                  {"protocol", protocolName(f.protocol)}, {"holdout", f.holdout.str()},
                                  {"target_pixels", f.target_pixels}, {"seen_in_training", f.seen_in_training}});
  for (const auto& s : summary) {
    nlohmann::json m = {{"method", s.method},       {"description", s.description}, {"los", s.los},
                        {"frames", s.frames},       {"mean", toJson(s.mean)},       {"mean_strict", toJson(s.mean_strict)},
                        {"pooled", toJson(s.pooled)},
                        {"median_time_ms", s.median_time_ms}};
    for (std::size_t b = 0; b < s.bins.size(); ++b) {
      nlohmann::json bj = toJson(s.bins[b]);
      bj["min_m"] = ev.options().bins[b].min;
      bj["max_m"] = ev.options().bins[b].max;
      m["bins"].push_back(bj);
    }
    for (std::size_t b = 0; b < s.gap_bins.size(); ++b) {
      nlohmann::json bj = toJson(s.gap_bins[b]);
      bj["min_px"] = ev.options().gap_bins[b].min;
      bj["max_px"] = ev.options().gap_bins[b].max;  // infinity is written as null
      m["gap_bins"].push_back(bj);
    }
    if (!s.candidates.empty()) {  // a fusion stage's weights, in the bins and gap bins above
      nlohmann::json& w = m["fill_weights"];
      w["candidates"] = s.candidates;
      for (const auto& b : s.weight_bins) w["bins"].push_back(weightsJson(s.candidates, b));
      for (const auto& b : s.weight_gap_bins) w["gap_bins"].push_back(weightsJson(s.candidates, b));
    }
    m["invented_geometry"] = inventedGeometryJson(s);
    if (!s.reliability.empty()) m["reliability"] = reliabilityJson(s);
    j["results"].push_back(m);
  }
  util::writeFileAtomically(dir + "/summary.json", j.dump(2) + "\n");
}

// Percent of `whole` with one decimal, or "–" when there is nothing to share.
std::string percent(std::size_t part, std::size_t whole) {
  return whole ? fixed(100.0 * static_cast<double>(part) / static_cast<double>(whole), 1) : "–";
}

void writeInventedGeometry(std::ostream& md, const Evaluator& ev, const std::vector<MethodSummary>& summary) {
  const UnsupportedPointsOptions& p = ev.options().points;
  for (double los : ev.options().los) {
    md << "\n## Invented geometry (LoS " << los << ")\n\nNo surface: the pixels whose ground truth says there is no "
          "surface (sky; frames with such a mask only), and the share of them a method gives a depth, and one below "
          "15 / 30 m. Unsupported points: the method's depth as the node's `points` (every n-th pixel, n = "
       << p.decimation << ", up to " << p.max_range << " m) more than " << p.min_height
       << " m above the lens within " << p.ahead << " m ahead that no input return within " << p.support_radius
       << " px and " << 100 * p.support_depth << " % of its depth supports (docs/evaluation.md).\n\n"
       << "| method | no-surface pixels | given a depth [%] | below 15 m [%] | below 30 m [%] | unsupported points "
          "per frame | unsupported points, all frames |\n|---|---|---|---|---|---|---|\n";
    for (const auto& s : summary) {
      if (s.los != los) continue;
      const NoSurfaceCounts& n = s.no_surface;
      md << "| " << s.method << " | " << n.pixels << " | " << percent(n.finite, n.pixels) << " | "
         << percent(n.below_15m, n.pixels) << " | " << percent(n.below_30m, n.pixels) << " | "
         << (s.frames ? fixed(static_cast<double>(s.unsupported_points) / static_cast<double>(s.frames), 1) : "–")
         << " | " << s.unsupported_points << " |\n";
    }
  }
}

// A number with `digits` decimals, or "–" for NaN.
std::string fixedOrDash(double v, int digits) { return std::isnan(v) ? "–" : fixed(v, digits); }

void writeReliability(std::ostream& md, const Evaluator& ev, const std::vector<MethodSummary>& summary) {
  for (double los : ev.options().los)
    for (const auto& s : summary) {
      if (s.los != los || s.reliability.empty()) continue;
      md << "\n## Confidence reliability: " << s.method << " (LoS " << los
         << ")\n\nThe scored pixels the method gave a depth, by its published confidence: the observed share whose "
            "depth is right, |error| < max(1 m, 5 % of the target) (a calibrated confidence matches its mean; "
            "no-surface pixels given a depth count as wrong), and per threshold (the node's `min_confidence`) the "
            "share kept, the RMSE of the kept surface pixels and the share of the no-surface pixels kept.\n\n"
            "| confidence | pixels | of them no surface | mean confidence | observed right [%] |\n|---|---|---|---|---|\n";
      for (const auto& b : s.reliability)
        md << "| " << fixed(b.lower, 1) << "–" << fixed(b.upper, 1) << " | " << b.pixels << " | " << b.no_surface << " | "
           << (b.pixels ? fixed(b.confidence_sum / b.pixels, 3) : "–") << " | " << percent(b.within, b.pixels) << " |\n";
      md << "\n| min_confidence | kept [%] | kept right [%] | kept RMSE [mm] | no surface kept [%] |\n"
            "|---|---|---|---|---|\n";
      for (const auto& t : s.reliability_thresholds)
        md << "| " << fixed(t.threshold, 1) << " | " << fixedOrDash(100 * t.kept_share, 1) << " | "
           << fixedOrDash(100 * t.within_share, 1) << " | " << fixedOrDash(t.rmse_mm, 1) << " | "
           << fixedOrDash(100 * t.no_surface_kept_share, 1) << " |\n";
    }
}

void writeMarkdown(const std::string& dir, const Evaluator& ev, const std::vector<MethodSummary>& summary,
                   const std::string& source) {
  std::ostringstream md;  // written whole, atomically, at the end
  md << "# Evaluation\n\nSource: `" << source << "`, " << ev.frames() << " frames.\n"
     << "Scoring: KITTI devkit, per image then averaged over images; a method's invalid pixels are filled as the devkit "
        "fills them (interpolateBackground) and every pixel with a target is scored. `coverage` is the share of those "
        "pixels the method predicted itself; `RMSE, miss = error` scores each missing prediction as 0 m instead.\n"
     << "Pipeline: `" << describe(ev.options().pipeline) << "` (projection of scans; the networks' anchoring and mask).\n";
  md << "\n## Frames\n\nTarget: `ground_truth` = the frame's ground truth; `held_out_lidar` = the withheld returns. "
        "Hold-out: what was withheld from every method's input (eval/holdout.h).\n\n"
        "| # | source | frame | stamp [ns] | target | hold-out | target pixels | rings | seen in training |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < ev.frameInfos().size(); ++i) {
    const FrameInfo& f = ev.frameInfos()[i];
    md << "| " << i << " | " << f.source.name << " | " << f.source.index << " | " << f.stamp_ns << " | "
       << protocolName(f.protocol) << " | " << f.holdout.str() << " | " << f.target_pixels << " | "
       << (f.holdout.needsScan() ? std::to_string(f.rings.rings) + " (" + data::ringSourceName(f.rings.source) + ")" : "–")
       << " | " << (ev.options().seen_in_training.empty() ? "not stated" : f.seen_in_training ? "**yes**" : "no") << " |\n";
  }
  for (double los : ev.options().los) {
    md << "\n## LoS " << los << "\n\n| method | RMSE mm | MAE mm | iRMSE 1/km | iMAE 1/km | δ<1.25 | coverage | "
          "RMSE mm, miss = error | ms/frame |\n"
       << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : summary) {
      if (s.los != los) continue;
      md << "| " << s.method << " | " << fixed(s.mean.rmse_mm, 1) << " | " << fixed(s.mean.mae_mm, 1) << " | "
         << fixed(s.mean.irmse_km, 2) << " | " << fixed(s.mean.imae_km, 2) << " | " << fixed(s.mean.delta1, 3) << " | "
         << fixed(s.mean.coverage, 3) << " | " << fixed(s.mean_strict.rmse_mm, 1) << " | " << fixed(s.median_time_ms, 1)
         << " |\n";
    }
  }
  // Tables per LoS and binning (by ground-truth distance, and by distance to the nearest input return): the
  // RMSE, the mean signed error (which way a method is wrong there), and how many of the scored pixels the bin
  // holds (a sparser input moves pixels into the far bins, where a method has to rely on the images).
  auto binTable = [&](double los, const std::string& quantity, const std::string& title,
                      const std::vector<DepthRange>& bins, const char* unit, std::vector<DepthMetrics> MethodSummary::*of,
                      const std::function<std::string(const DepthMetrics& bin, const DepthMetrics& all)>& cell) {
    md << "\n## " << quantity << " per " << title << " (LoS " << los << ")\n\n| method |";
    for (const auto& b : bins) md << " " << binName(b, unit) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < bins.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& s : summary) {
      if (s.los != los) continue;
      md << "| " << s.method << " |";
      for (const auto& b : s.*of) md << " " << (b.pixels ? cell(b, s.mean) : "–") << " |";
      md << "\n";
    }
  };
  // A fusion stage's mean weight of each candidate per bin: one row per method and candidate.
  auto weightTable = [&](double los, const std::string& title, const std::vector<DepthRange>& bins, const char* unit,
                         std::vector<std::vector<double>> MethodSummary::*of) {
    md << "\n## Mean fill-fusion weight per " << title << " (LoS " << los << ")\n\n| method | candidate |";
    for (const auto& b : bins) md << " " << binName(b, unit) << " |";
    md << "\n|---|---|";
    for (std::size_t i = 0; i < bins.size(); ++i) md << "---|";
    md << "\n";
    for (const auto& s : summary) {
      if (s.los != los || s.candidates.empty()) continue;
      for (std::size_t k = 0; k < s.candidates.size(); ++k) {
        md << "| " << s.method << " | " << s.candidates[k] << " |";
        for (const auto& b : s.*of) md << " " << (b.empty() ? "–" : fixed(b[k], 3)) << " |";
        md << "\n";
      }
    }
  };
  const auto rmse = [](const DepthMetrics& b, const DepthMetrics&) { return fixed(b.rmse_mm, 1); };
  const auto bias = [](const DepthMetrics& b, const DepthMetrics&) { return fixed(b.bias_mm, 1); };
  const auto share = [](const DepthMetrics& b, const DepthMetrics& all) {
    return fixed(100.0 * static_cast<double>(b.pixels) / static_cast<double>(std::max<std::size_t>(all.pixels, 1)), 1);
  };
  for (double los : ev.options().los)
    for (const auto& [title, bins, unit, of] :
         {std::make_tuple(std::string("ground-truth distance"), ev.options().bins, "m", &MethodSummary::bins),
          std::make_tuple(std::string("distance to the nearest LiDAR input pixel"), ev.options().gap_bins, "px",
                          &MethodSummary::gap_bins)}) {
      binTable(los, "RMSE [mm]", title, bins, unit, of, rmse);
      binTable(los, "Mean signed error [mm] (prediction - ground truth)", title, bins, unit, of, bias);
      binTable(los, "Share of the scored pixels [%]", title, bins, unit, of, share);
    }
  const bool any_weights =
      std::any_of(summary.begin(), summary.end(), [](const MethodSummary& s) { return !s.candidates.empty(); });
  if (any_weights)
    md << "\n## Fill fusion\n\nThe mean weight the fill-fusion stage gives each of its candidates over the scored "
          "pixels (per image, averaged over images), reported with the network's own output (listereo_net).\n";
  for (double los : any_weights ? ev.options().los : std::vector<double>{}) {
    weightTable(los, "ground-truth distance", ev.options().bins, "m", &MethodSummary::weight_bins);
    weightTable(los, "distance to the nearest LiDAR input pixel", ev.options().gap_bins, "px",
                &MethodSummary::weight_gap_bins);
  }
  writeInventedGeometry(md, ev, summary);
  writeReliability(md, ev, summary);
  md << "\n## Methods\n\n";
  for (const auto& s : summary)
    if (s.los == ev.options().los.front()) md << "- `" << s.method << "`: " << s.description << "\n";
  util::writeFileAtomically(dir + "/summary.md", md.str());
}

void writeCsv(const std::string& dir, const Evaluator& ev) {
  std::ostringstream csv;  // written whole, atomically, at the end
  csv << "frame,source,stamp_ns,method,los,protocol,holdout,seen_in_training,rmse_mm,mae_mm,irmse_1_per_km,"
         "imae_1_per_km,delta1,coverage,rmse_miss_as_error_mm,pixels,input_pixels,time_ms,no_surface_pixels,"
         "no_surface_pixels_with_depth,no_surface_pixels_below_15m,no_surface_pixels_below_30m,"
         "unsupported_points_ahead\n";
  for (const auto& r : ev.records()) {
    const FrameInfo& f = ev.frameInfos().at(r.frame);
    csv << r.frame << "," << f.source.name << "," << r.stamp_ns << "," << r.method << "," << r.los << ","
        << protocolName(r.protocol) << "," << f.holdout.str() << "," << f.seen_in_training << ","
        << r.metrics.rmse_mm << "," << r.metrics.mae_mm << "," << r.metrics.irmse_km << "," << r.metrics.imae_km << ","
        << r.metrics.delta1 << "," << r.metrics.coverage << "," << r.metrics_strict.rmse_mm << "," << r.metrics.pixels
        << "," << r.input_pixels << "," << r.time_ms << "," << r.no_surface.pixels << "," << r.no_surface.finite << ","
        << r.no_surface.below_15m << "," << r.no_surface.below_30m << "," << r.unsupported_points << "\n";
  }
  util::writeFileAtomically(dir + "/frames.csv", csv.str());
}

void writePlots(const std::string& dir, const Evaluator& ev, const std::vector<MethodSummary>& summary) {
  std::map<std::string, util::PlotSeries> by_los, by_range;
  const double los0 = ev.options().los.front();
  for (const auto& s : summary) {
    by_los[s.method].label = s.method;
    by_los[s.method].x.push_back(s.los);
    by_los[s.method].y.push_back(s.mean.rmse_mm);
    if (s.los != los0) continue;
    util::PlotSeries& r = by_range[s.method];
    r.label = s.method;
    for (std::size_t b = 0; b < s.bins.size(); ++b) {
      r.x.push_back(0.5 * (ev.options().bins[b].min + ev.options().bins[b].max));
      r.y.push_back(s.bins[b].pixels ? s.bins[b].rmse_mm : NAN);
    }
  }
  auto values = [](const std::map<std::string, util::PlotSeries>& m) {
    std::vector<util::PlotSeries> v;
    for (const auto& [k, s] : m) v.push_back(s);
    return v;
  };
  if (ev.options().los.size() > 1) {
    util::PlotOptions o;
    o.title = "RMSE vs level of sparsity (input fraction of LiDAR pixels)";
    o.x_label = "LoS";
    o.y_label = "RMSE [mm]";
    o.log_x = true;
    util::writeLinePlot(dir + "/rmse_vs_los.png", values(by_los), o);
  }
  util::PlotOptions o;
  o.title = "RMSE per ground-truth distance bin (bin centre)";
  o.x_label = "distance [m]";
  o.y_label = "RMSE [mm]";
  util::writeLinePlot(dir + "/rmse_vs_distance.png", values(by_range), o);
}

void writePanels(const std::string& dir, const Evaluator& ev) {
  for (const auto& p : ev.panels()) {
    std::vector<cv::Mat> rows = {labelled(p.input, "input: left image + sparse depth")};
    for (const auto& [name, depth] : p.depth) {
      cv::Mat row;
      cv::hconcat(labelled(withDepthColourBar(depth), name + ": depth"), labelled(p.error.at(name), name + ": |error| 0-5 m"), row);
      rows.push_back(row);
    }
    // The input row is half as wide as the method rows: pad it with black.
    const int width = rows.size() > 1 ? rows[1].cols : rows[0].cols;
    cv::copyMakeBorder(rows[0], rows[0], 0, 0, 0, width - rows[0].cols, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::Mat panel;
    cv::vconcat(rows, panel);
    std::ostringstream name;
    name << dir << "/frame_" << std::setw(4) << std::setfill('0') << p.frame << ".png";
    util::writeImageFile(name.str(), panel);
  }
}

}  // namespace

void writeReport(const std::string& dir, const Evaluator& evaluator, const std::string& source) {
  fs::create_directories(dir);
  const auto summary = evaluator.summary();
  writeJson(dir, evaluator, summary, source);
  writeMarkdown(dir, evaluator, summary, source);
  writeCsv(dir, evaluator);
  writePlots(dir, evaluator, summary);
  writePanels(dir, evaluator);
}

}  // namespace listereo::eval
