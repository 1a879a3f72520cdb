#include "listereo/core/pipeline_options.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace listereo {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

util::options::Fields pipelineFields(PipelineOptions& o) {
  util::options::Fields f;
  f.group("projection");
  f.add("min_range", o.projection.min_range, "LiDAR returns closer than this are dropped (the ego vehicle, mount)")
      .unit("m").atLeast(0).runtime();
  // Its lower bound is min_range: problems() checks the pair.
  f.add("max_range", o.projection.max_range, "LiDAR returns farther than this are dropped (an HDL-64E's rated range)").unit("m").runtime();
  f.add("min_depth", o.projection.min_depth, "returns with a camera depth below this are behind the camera")
      .unit("m").above(0).runtime();
  f.group("sync");
  f.add("approximate_sync", o.sync.approximate, "message_filters ApproximateTime; false: ExactTime, for bags whose topics share one stamp per frame");
  f.add("queue_size", o.sync.queue_size, "messages kept per input while waiting for a match")
      .atLeast(1).atMost(kMaxQueueSize).note("messages kept per input: each holds an image or a scan of megabytes");
  f.add("max_interval", o.sync.max_interval, "largest stamp spread within one synced set (ApproximateTime)")
      .unit("s").atLeast(0).note("0 = unbounded");
  f.group("output");
  f.add("lidar_anchoring", o.anchoring.enabled,
        "multiply the network's depth by the locally smoothed LiDAR/prediction ratio (core/lidar_anchoring.h, not in the "
        "paper); false: the network's own output, after its fill fusion")
      .runtime();
  // Off by default: the fill fusion extends the fills above the top ring, which scores better than no depth there.
  f.add("mask_above_scan", o.mask_above_scan.enabled,
        "NaN depth, disparity and points (confidence 0) above the LiDAR's top ring (core/scan_coverage.h); false: "
        "the fills extended upwards, blended with the network")
      .runtime();
  f.add("mask_above_scan_margin", o.mask_above_scan.margin, "rows kept above the highest return, besides half the ring spacing measured in the scan")
      .unit("px").atLeast(0).runtime();
  f.add("mask_above_scan_min_confidence", o.mask_above_scan.min_confidence,
        "with mask_above_scan false and a validity head: above the top ring, where only the stereo constrains the "
        "network, NaN depth and disparity where `confidence/image` is below this")
      .atLeast(0).atMost(1).note("a probability; 0 = off").runtime();
  return f;
}

std::vector<std::string> PipelineOptions::problems() const {
  PipelineOptions copy = *this;  // the fields refer to a struct they may write; this one is const
  std::vector<std::string> out = util::options::rangeProblems(pipelineFields(copy));
  const auto& p = projection;
  if (std::isfinite(p.min_range) && !(std::isfinite(p.max_range) && p.max_range > p.min_range))
    out.push_back("min_range = " + number(p.min_range) + " and max_range = " + number(p.max_range) +
                  " [m]: min_range must be less than max_range (every LiDAR return would be dropped)");
  return out;
}

void PipelineOptions::validate() const {
  std::string all;
  for (const auto& p : problems()) all += (all.empty() ? "" : "; ") + p;
  if (!all.empty()) throw std::invalid_argument(all);
}

PipelineOptions loadPipelineOptions(const std::string& yaml_path) {
  const std::string source = "pipeline options " + yaml_path;
  std::ifstream in(yaml_path);
  if (!in) throw std::runtime_error(source + ": cannot read the file");
  std::stringstream text;
  text << in.rdbuf();
  PipelineOptions o;
  try {
    util::options::readYaml(text.str(), pipelineFields(o), source);
    o.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(source, 0) == 0 ? what : source + ": " + what);
  }
  return o;
}

std::string describe(const PipelineOptions& o) {
  PipelineOptions copy = o;
  std::ostringstream s;
  s << std::boolalpha;
  const util::options::Fields fields = pipelineFields(copy);
  for (const auto& f : fields.all()) {
    s << (s.tellp() > 0 ? " " : "") << f.key << "=";
    std::visit([&](const auto& ref) {
      using T = std::remove_pointer_t<std::decay_t<decltype(ref)>>;
      if constexpr (std::is_arithmetic_v<T>) s << *ref;  // the pipeline's keys are bool, int and double
    }, f.ref);
  }
  return s.str();
}

}  // namespace listereo
