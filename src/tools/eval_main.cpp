// listereo_eval: scores LiStereo checkpoints and the classical baselines on every synced frame
// of bags, or of a generated synthetic sequence, and writes a report folder.
//
//   listereo_eval --bag drive.bag [--bag more.bag] --methods ip_basic,sgbm,listereo:models/listereo_lite.pt
//                 [--holdout rings:4] [--los 0.01,0.1,0.3,0.6,0.8,1] [--out out/eval] [--max-frames N]
//   listereo_eval --sim-seed 7 --sim-frames 20 ...       (synthetic street, ground truth)
//   listereo_eval ... --adapt 100   (each network also after 100 adaptation steps on the frames' inputs)
// Every run uses config/pipeline.yaml (or --pipeline FILE): the projection, anchoring and mask the node runs.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "listereo/eval/evaluator.h"
#include "listereo/eval/listereo_method.h"
#include "listereo/eval/report.h"
#include "listereo/rosio/bag_frame_reader.h"
#include "listereo/sim/generator.h"
#include "listereo/train/adaptation.h"
#include "listereo/util/command_line.h"
#include "listereo/util/options.h"
#include "listereo/util/package_paths.h"
#include "listereo/util/write_signals.h"

using namespace listereo;

namespace {

struct Args {
  std::vector<std::string> bags;
  long sim_seed = -1;
  int sim_frames = 20;
  std::vector<std::string> methods = {"nearest", "ip_basic", "sgbm"};
  eval::EvalOptions options;
  std::string out = "out/eval";
  std::size_t max_frames = 0;
  std::string device = "auto";
  std::string precision = "auto";
  int threads = 0;
  double min_confidence = listereo::kDefaultMinConfidence;  // the node's min_confidence, for listereo:CKPT
  bool mask_saturated = false;  // the node's mask_saturated, for listereo:CKPT
  std::string lidar = "auto";
  std::string pipeline;  // "": the package's config/pipeline.yaml, found at run time (package_paths.h)
  bool skip_bad_frames = false;
  std::int64_t adapt_steps = 0;  // --adapt N: each network also scored after N adaptation steps
  std::vector<std::pair<std::string, std::string>> adapt_overrides;  // --adapt-set KEY=VALUE
};

util::CommandLine commandLine(Args& a) {
  util::CommandLine cl("listereo_eval", "(--bag FILE... | --sim-seed S [--sim-frames N]) [options]",
                       "Scores LiStereo checkpoints and the classical baselines on every synced frame of bags, or of a\n"
                       "generated synthetic street, and writes a report folder (summary.md, summary.json, panels).");
  cl.repeated("--bag", a.bags, "FILE", "a bag to score");
  cl.option("--sim-seed", "S", "score a synthetic street of this seed (ground truth)", "",
            [&a](const std::string& v) { a.sim_seed = static_cast<long>(util::parseInteger(v, 0)); });
  cl.option("--sim-frames", a.sim_frames, "N", "frames of the synthetic street");
  cl.option("--methods", "LIST",
            "comma-separated: nearest, ip_basic, ip_basic_noextrap, sgbm, sgbm_hh, fusion_range,\n"
            "fusion_disagree, and per checkpoint: listereo:CHECKPOINT (as the nodelet publishes\n"
            "it: anchored to the LiDAR input), listereo_fused:CHECKPOINT (its final output, after\n"
            "its fill fusion, not anchored; listereo_raw: is the old name), listereo_net:CHECKPOINT\n"
            "(the network's own depth before the fill fusion; with its weights per band)",
            "nearest,ip_basic,sgbm", [&a](const std::string& v) { a.methods = util::splitList(v); });
  cl.option("--los", "LIST", "levels of sparsity, fractions of the LiDAR pixels kept", "1", [&a](const std::string& v) {
    a.options.los.clear();
    for (const auto& x : util::splitList(v)) a.options.los.push_back(util::parseNumber(x));
  });
  cl.option("--out", a.out, "DIR", "report folder");
  cl.option("--max-frames", "N", "per bag; 0 = all", "0",
            [&a](const std::string& v) { a.max_frames = static_cast<std::size_t>(util::parseInteger(v, 0)); });
  cl.option("--visualize", a.options.visualize_frames, "N", "frames with image panels");
  cl.option("--holdout", "SPEC",
            "what is withheld from every method's input, on every frame (eval/holdout.h):\n"
            "rings:K (every K-th laser ring), input-rings:K (only every K-th ring kept: a\n"
            "sparser sensor), rows:K (every K-th occupied row of a sparse depth image),\n"
            "pixels:F (a fraction of the pixels), none. The target is the frame's ground\n"
            "truth where it has one, else the withheld returns. Default: none on frames\n"
            "with ground truth, pixels:0.2 (--held-out) on the others",
            "", [&a](const std::string& v) { a.options.holdout = eval::HoldoutSpec::parse(v); });
  cl.option("--held-out", "F", "the default pixel fraction withheld where there is no ground truth", "0.2",
            [&a](const std::string& v) { a.options.held_out = eval::HoldoutSpec::parse("pixels:" + v); });
  cl.option("--pipeline", a.pipeline, "FILE", "projection / anchoring / mask settings (default: the package's config/pipeline.yaml)");
  cl.option("--seen-in-training", "LIST",
            "bag file names whose frames the networks saw in training: the report\n"
            "marks every frame seen or unseen (models/MODEL.md says what the shipped model saw)",
            "", [&a](const std::string& v) { a.options.seen_in_training = util::splitList(v); });
  cl.flag("--skip-bad-frames", a.skip_bad_frames, "report a frame that cannot be scored and go on (default: stop with the error)");
  cl.option("--adapt", "N",
            "each listereo method is also scored after N self-supervised adaptation steps\n"
            "(train/adaptation.h) on the evaluated frames' inputs only: their images and the\n"
            "LiDAR returns the methods get, never a held-out return or the ground truth; the\n"
            "adapted weights go to OUT/<checkpoint>_adaptN.pt, both rows in one table",
            "0", [&a](const std::string& v) { a.adapt_steps = util::parseInteger(v, 0); });
  cl.option("--adapt-set", "KEY=VALUE",
            "a training key of that adaptation, as listereo_adapt --set (e.g. learning_rate=2e-5);\n"
            "repeatable",
            "", [&a](const std::string& v) { a.adapt_overrides.push_back(util::options::splitSetting(v)); });
  cl.option("--points-decimation", a.options.points.decimation, "N",
            "the node's points_decimation, for the invented-geometry count of published points");
  cl.option("--points-max-range", "M", "[m] the node's points_max_range, for that count", "80",
            [&a](const std::string& v) { a.options.points.max_range = static_cast<float>(util::parseNumber(v)); });
  cl.option("--min-confidence", a.min_confidence, "C",
            "the node's min_confidence for listereo:CKPT: no depth where its confidence is below C\n"
            "(0 = off; as the node, only a validity head's confidence is thresholded)");
  cl.flag("--mask-saturated", a.mask_saturated,
          "the node's mask_saturated for listereo:CKPT: no depth where the network saturates at d_max");
  cl.option("--lidar", a.lidar, "auto|cloud|sparse_depth", "the bag's LiDAR input");
  cl.option("--device", a.device, "auto|cpu|cuda", "for LiStereo checkpoints");
  cl.option("--precision", a.precision, "auto|float32|bfloat16", "for LiStereo checkpoints, as the node's precision");
  cl.option("--threads", a.threads, "N", "for LiStereo checkpoints; 0 = all cores");
  return cl;
}

// A checkpoint method is PREFIX:FILE, one prefix per output of the network (eval/listereo_method.h).
struct NetworkPrefix {
  std::string prefix;
  eval::LiStereoOutput output;
  bool renamed = false;  // an old name, still accepted
};
const NetworkPrefix kNetworks[] = {{"listereo:", eval::LiStereoOutput::Published},
                                   {"listereo_fused:", eval::LiStereoOutput::Fused},
                                   {"listereo_net:", eval::LiStereoOutput::Network},
                                   {"listereo_raw:", eval::LiStereoOutput::Fused, true}};

std::vector<std::unique_ptr<eval::DepthMethod>> makeMethods(const Args& a) {
  std::vector<std::unique_ptr<eval::DepthMethod>> m;
  for (const auto& name : a.methods) {
    bool network = false;
    for (const auto& n : kNetworks) {
      if (name.rfind(n.prefix, 0) != 0) continue;
      if (n.renamed)
        std::cerr << "listereo_eval: listereo_raw: is renamed listereo_fused: (the fill fusion's output without "
                     "anchoring, not the network alone: listereo_net: is that); scoring it as listereo_fused\n";
      eval::LiStereoMethodOptions o;
      o.device = a.device;
      o.precision = a.precision;
      o.threads = a.threads;
      o.output = n.output;
      o.frame.pipeline = a.options.pipeline;  // the node's frame settings
      o.frame.mask_saturated = a.mask_saturated;
      o.frame.min_confidence = a.min_confidence;
      m.push_back(eval::makeLiStereoMethod(name.substr(n.prefix.size()), o));
      network = true;
    }
    if (!network) m.push_back(eval::makeBaseline(name));
  }
  return m;
}

using FrameCallback = std::function<void(const StereoLidarFrame&, const StereoLidarRig&, const eval::FrameSource&)>;

// Every frame of the synthetic sequence and the bags, in order; returns what they were (for the report).
std::string forEachFrame(const Args& args, const FrameCallback& add) {
  std::string source;
  auto progress = [&](std::size_t n, const std::string& what) {
    std::cerr << "\r" << what << ": frame " << n << std::flush;
  };
  if (args.sim_seed >= 0) {
    sim::SimConfig cfg;
    cfg.seed = static_cast<std::uint64_t>(args.sim_seed);
    cfg.frames = args.sim_frames;
    const sim::Generator gen(cfg);
    const std::string name = "synthetic seed " + std::to_string(cfg.seed);
    for (int i = 0; i < gen.frameCount(); ++i) {
      add(gen.frame(i).frame, gen.rig(), {name, static_cast<std::size_t>(i)});
      progress(i + 1, name);
    }
    source = "synthetic street, seed " + std::to_string(cfg.seed) + ", " + std::to_string(cfg.frames) + " frames";
  }
  if (!args.bags.empty()) {
    listereo::rosio::BagReaderOptions ro;
    ro.max_frames = args.max_frames;
    ro.sync = listereo::rosio::SyncPolicy::from(args.options.pipeline.sync);
    ro.lidar = args.lidar == "cloud"          ? listereo::rosio::LidarInput::kCloud
               : args.lidar == "sparse_depth" ? listereo::rosio::LidarInput::kSparseDepth
                                              : listereo::rosio::LidarInput::kAuto;
    const listereo::rosio::BagFrameReader reader(ro);
    for (const auto& bag : args.bags) {
      std::size_t n = 0;
      const std::string name = std::filesystem::path(bag).filename().string();
      try {
        reader.read(bag, [&](const StereoLidarFrame& f, const StereoLidarRig& rig) {
          add(f, rig, {name, n});
          progress(++n, bag);
        });
      } catch (const std::exception& e) {
        // rosbag's own words for a bag whose recorder was killed; say what fixes it.
        const std::string what = e.what();
        if (what.find("unindexed") != std::string::npos)
          throw std::runtime_error(what + " (a truncated or unindexed bag: `rosbag reindex " + bag + "` repairs it)");
        throw;
      }
      source += (source.empty() ? "" : ", ") + bag;
    }
  }
  return source;
}

// --adapt: every network adapted on what the methods get from the frames (images, LiDAR input after the
// hold-out) and nothing else, written to the report folder; its method follows the original's in the table.
void addAdaptedMethods(Args& args) {
  const auto network = [](const std::string& name) {
    for (const auto& n : kNetworks)
      if (name.rfind(n.prefix, 0) == 0) return true;
    return false;
  };
  if (std::none_of(args.methods.begin(), args.methods.end(), network))
    throw std::invalid_argument("--adapt needs a listereo:, listereo_fused: or listereo_net:CHECKPOINT method to adapt");
  std::vector<data::TrainingSample> samples;
  const std::string source = forEachFrame(args, [&](const StereoLidarFrame& f, const StereoLidarRig& rig,
                                                    const eval::FrameSource&) {
    try {
      const cv::Mat input = eval::methodInput(f, rig, args.options);
      samples.push_back(train::adaptationSample({f.left, f.right, input, rig.camera}));
    } catch (const std::invalid_argument&) {
      // not scorable either: the scoring pass reports it (or stops)
    }
  });
  std::cerr << "\n";
  if (samples.empty()) throw std::runtime_error("--adapt: no frame gives an input to adapt on");
  std::filesystem::create_directories(args.out);
  const std::string description = std::to_string(samples.size()) + " evaluated frames' inputs (" + source + ")";
  std::map<std::string, std::string> adapted;  // checkpoint -> its adapted file (the outputs of one share it)
  std::vector<std::string> methods;
  for (const auto& name : args.methods) {
    methods.push_back(name);
    for (const auto& network : kNetworks) {
      const std::string& prefix = network.prefix;
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string checkpoint = name.substr(prefix.size());
      auto [it, fresh] = adapted.try_emplace(checkpoint, args.out + "/" + std::filesystem::path(checkpoint).stem().string() +
                                                             "_adapt" + std::to_string(args.adapt_steps) + ".pt");
      if (fresh) {
        train::AdaptationOptions o;
        o.steps = args.adapt_steps;
        o.train.threads = args.threads;
        o.overrides = args.adapt_overrides;
        std::cerr << "listereo_eval: adapting " << checkpoint << " for " << o.steps << " steps on " << description << "\n";
        train::adaptCheckpoint(checkpoint, it->second, train::AdaptationData::inMemory(samples, description), o,
                               args.device, std::cerr);
      }
      methods.push_back(prefix + it->second);
    }
  }
  args.methods = methods;
}

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  Args args;
  util::CommandLine cl = commandLine(args);
  const auto check = [&] {
    if (args.bags.empty() && args.sim_seed < 0) throw util::UsageError("give --bag or --sim-seed");
  };
  if (const auto exit_code = cl.parseOrExit(argc, argv, check)) return *exit_code;
  try {
    args.options.pipeline = loadPipelineOptions(args.pipeline.empty() ? util::packageFile("config/pipeline.yaml") : args.pipeline);
    if (args.adapt_steps > 0) addAdaptedMethods(args);
    eval::Evaluator evaluator(makeMethods(args), args.options);
    std::size_t skipped = 0;
    // One frame that cannot be scored (a malformed message, a frame without a target) stops the run,
    // or, with --skip-bad-frames, is reported and left out.
    auto add = [&](const StereoLidarFrame& f, const StereoLidarRig& rig, const eval::FrameSource& src) {
      try {
        evaluator.addFrame(f, rig, src);
      } catch (const std::invalid_argument& e) {
        if (!args.skip_bad_frames)
          throw std::runtime_error(src.name + " frame " + std::to_string(src.index) + ": " + e.what() +
                                   " (--skip-bad-frames leaves such frames out)");
        std::cerr << "\nlistereo_eval: skipped " << src.name << " frame " << src.index << ": " << e.what() << "\n";
        ++skipped;
      }
    };
    const std::string source = forEachFrame(args, add);
    std::cerr << "\n";
    if (evaluator.frames() == 0) throw std::runtime_error("no frame could be scored");
    if (skipped) std::cerr << "listereo_eval: " << skipped << " frames skipped (see above)\n";
    eval::writeReport(args.out, evaluator, source);
    std::cout << "wrote " << args.out << "/summary.md (" << evaluator.frames() << " frames)\n";
  } catch (const std::exception& e) {
    std::cerr << "\nlistereo_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
