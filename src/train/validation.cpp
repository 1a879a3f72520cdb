#include "listereo/train/validation.h"

#include <algorithm>
#include <limits>

#include "listereo/eval/evaluator.h"
#include "listereo/net/engine.h"

namespace listereo::train {
namespace {

// The network being trained as an evaluation method (weights shared, not copied).
class TrainedModelMethod : public eval::DepthMethod {
 public:
  explicit TrainedModelMethod(net::Engine& engine) : engine_(engine) {}
  std::string name() const override { return "listereo"; }
  std::string description() const override { return "the model being trained (" + engine_.config().name + ")"; }
  cv::Mat complete(const eval::MethodInput& in) override {
    return engine_.infer(in.left, in.right, in.sparse, in.camera).depth;
  }

 private:
  net::Engine& engine_;
};

std::string protocolsOf(const eval::Evaluator& e) {
  const auto p = e.protocols();
  if (p.size() == 2) return "both";
  return p.empty() ? "none" : eval::protocolName(p.front());
}

}  // namespace

std::vector<ValidationRecord> validate(net::LiStereoNet& model, const data::SampleSet& samples,
                                       const ValidationOptions& options) {
  net::EngineOptions engine_options;
  engine_options.device = options.device;
  engine_options.threads = options.threads;
  net::Engine engine(model, engine_options);  // switches the shared module to eval mode
  std::vector<ValidationRecord> out;
  try {
    std::vector<std::unique_ptr<eval::DepthMethod>> methods;
    methods.push_back(std::make_unique<TrainedModelMethod>(engine));
    for (const auto& b : options.baselines) methods.push_back(eval::makeBaseline(b));
    eval::EvalOptions eval_options;
    eval_options.visualize_frames = 0;
    eval::Evaluator evaluator(std::move(methods), eval_options);
    const std::size_t n = options.max_frames > 0 ? std::min(options.max_frames, samples.size()) : samples.size();
    for (std::size_t i = 0; i < n; ++i) {
      const data::TrainingSample s = samples.read(i);
      StereoLidarFrame frame;
      frame.stamp_ns = s.stamp_ns;
      frame.left = s.left;
      frame.right = s.right;
      frame.depth_sparse = s.sparse;
      if (!s.gt.empty()) {  // +Inf is "no surface" (TrainingSample::gt): the evaluator takes it as its mask
        frame.no_surface = s.gt == std::numeric_limits<float>::infinity();
        frame.depth_gt = s.gt.clone();
        frame.depth_gt.setTo(0.f, frame.no_surface);
      }
      StereoLidarRig rig;
      rig.camera = s.camera;
      evaluator.addFrame(frame, rig);
    }
    for (const auto& m : evaluator.summary()) {
      ValidationRecord r{0, 0, m.method, protocolsOf(evaluator), m.frames, m.mean};
      if (m.no_surface.pixels > 0)
        r.no_surface_below_30m = static_cast<double>(m.no_surface.below_30m) / static_cast<double>(m.no_surface.pixels);
      out.push_back(r);
    }
  } catch (...) {
    model->train();
    throw;
  }
  model->train();
  return out;
}

}  // namespace listereo::train
