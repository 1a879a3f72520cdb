// listereo_eval: scores LiStereo checkpoints and the classical baselines on every synced frame
// of bags, or of a generated synthetic sequence, and writes a report folder.
//
//   listereo_eval --bag drive.bag [--bag more.bag] --methods ip_basic,sgbm,listereo:models/listereo_lite.pt
//                 [--los 0.01,0.1,0.3,0.6,0.8,1] [--out out/eval] [--max-frames N] [--visualize 3]
//   listereo_eval --sim-seed 7 --sim-frames 20 ...       (synthetic street, ground truth)
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "listereo/eval/evaluator.h"
#include "listereo/eval/listereo_method.h"
#include "listereo/eval/report.h"
#include "listereo/ros/bag_frame_reader.h"
#include "listereo/sim/generator.h"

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
  int threads = 0;
  std::string lidar = "auto";
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

int usage(const std::string& error = "") {
  if (!error.empty()) std::cerr << "listereo_eval: " << error << "\n";
  std::cerr << "usage: listereo_eval (--bag FILE... | --sim-seed S [--sim-frames N]) [options]\n"
               "  --methods LIST    comma-separated: nearest, ip_basic, ip_basic_noextrap, sgbm, listereo:CHECKPOINT\n"
               "                    (anchored to the LiDAR input, as the nodelet runs it), listereo_raw:CHECKPOINT\n"
               "                    (the network's output alone)\n"
               "                    (default nearest,ip_basic,sgbm)\n"
               "  --los LIST        levels of sparsity, fractions of the LiDAR pixels kept (default 1)\n"
               "  --out DIR         report folder (default out/eval)\n"
               "  --max-frames N    per bag (default all)\n"
               "  --visualize N     frames with image panels (default 3)\n"
               "  --held-out F      fraction of LiDAR pixels withheld where there is no ground truth (default 0.2)\n"
               "  --lidar auto|cloud|sparse_depth   the bag's LiDAR input (default auto)\n"
               "  --device auto|cpu|cuda, --threads N   for LiStereo checkpoints\n";
  return 2;
}

bool parse(int argc, char** argv, Args& a, std::string& error) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k.rfind("__", 0) == 0) continue;  // roslaunch's __name:= etc.
    if (i + 1 >= argc) return error = "missing value after " + k, false;
    const std::string v = argv[++i];
    try {
      if (k == "--bag") a.bags.push_back(v);
      else if (k == "--sim-seed") a.sim_seed = std::stol(v);
      else if (k == "--sim-frames") a.sim_frames = std::stoi(v);
      else if (k == "--methods") a.methods = splitList(v);
      else if (k == "--los") {
        a.options.los.clear();
        for (const auto& x : splitList(v)) a.options.los.push_back(std::stod(x));
      } else if (k == "--out") a.out = v;
      else if (k == "--max-frames") a.max_frames = std::stoul(v);
      else if (k == "--visualize") a.options.visualize_frames = std::stoi(v);
      else if (k == "--held-out") a.options.held_out_fraction = std::stod(v);
      else if (k == "--lidar") a.lidar = v;
      else if (k == "--device") a.device = v;
      else if (k == "--threads") a.threads = std::stoi(v);
      else return error = "unknown option " + k, false;
    } catch (const std::exception&) {
      return error = "bad value '" + v + "' for " + k, false;
    }
  }
  if (a.bags.empty() && a.sim_seed < 0) return error = "give --bag or --sim-seed", false;
  return true;
}

std::vector<std::unique_ptr<eval::DepthMethod>> makeMethods(const Args& a) {
  std::vector<std::unique_ptr<eval::DepthMethod>> m;
  // A checkpoint method is "listereo:FILE" (anchored, as the nodelet runs it) or "listereo_raw:FILE".
  const std::pair<std::string, bool> networks[] = {{"listereo:", true}, {"listereo_raw:", false}};
  for (const auto& name : a.methods) {
    bool network = false;
    for (const auto& [prefix, anchored] : networks)
      if (name.rfind(prefix, 0) == 0) {
        m.push_back(eval::makeLiStereoMethod(name.substr(prefix.size()), a.device, a.threads, anchored));
        network = true;
      }
    if (!network) m.push_back(eval::makeBaseline(name));
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::string error;
  if (!parse(argc, argv, args, error)) return usage(error);
  try {
    eval::Evaluator evaluator(makeMethods(args), args.options);
    std::string source;
    auto progress = [&](std::size_t n, const std::string& what) {
      std::cerr << "\r" << what << ": frame " << n << std::flush;
    };
    if (args.sim_seed >= 0) {
      sim::SimConfig cfg;
      cfg.seed = static_cast<std::uint64_t>(args.sim_seed);
      cfg.frames = args.sim_frames;
      const sim::Generator gen(cfg);
      for (int i = 0; i < gen.frameCount(); ++i) {
        evaluator.addFrame(gen.frame(i).frame, gen.calib());
        progress(i + 1, "synthetic seed " + std::to_string(cfg.seed));
      }
      source = "synthetic street, seed " + std::to_string(cfg.seed) + ", " + std::to_string(cfg.frames) + " frames";
    }
    if (!args.bags.empty()) {
      listereo::ros::BagReaderOptions ro;
      ro.max_frames = args.max_frames;
      ro.lidar = args.lidar == "cloud"          ? listereo::ros::LidarInput::kCloud
                 : args.lidar == "sparse_depth" ? listereo::ros::LidarInput::kSparseDepth
                                                : listereo::ros::LidarInput::kAuto;
      const listereo::ros::BagFrameReader reader(ro);
      for (const auto& bag : args.bags) {
        std::size_t n = 0;
        reader.read(bag, [&](const StereoLidarFrame& f, const KittiStereoCalib& calib) {
          evaluator.addFrame(f, calib);
          progress(++n, bag);
        });
        source += (source.empty() ? "" : ", ") + bag;
      }
    }
    std::cerr << "\n";
    eval::writeReport(args.out, evaluator, source);
    std::cout << "wrote " << args.out << "/summary.md (" << evaluator.frames() << " frames)\n";
  } catch (const std::exception& e) {
    std::cerr << "\nlistereo_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
