#include "listereo/net/model_config.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "listereo/util/atomic_file.h"
#include "listereo/util/options.h"

namespace listereo::net {
namespace {

// One list of fields drives parsing, writing and comparison (util/options.h), so they cannot drift apart.
util::options::Fields fields(ModelConfig& c) {
  util::options::Fields f;
  f.add("name", c.name)
      .choice("backbone", c.backbone,
              {{Backbone::resnet50, toString(Backbone::resnet50)}, {Backbone::resnet18, toString(Backbone::resnet18)}})
      .add("stem_channels", c.stem_channels)
      .add("stage_channels", c.stage_channels)
      .add("stage_blocks", c.stage_blocks)
      .add("feature_channels", c.feature_channels)
      .add("feature_stride", c.feature_stride)
      .add("max_displacement", c.max_displacement)
      .add("transform_channels", c.transform_channels)
      .add("psp_bins", c.psp_bins)
      .add("context_channels", c.context_channels)
      .add("fusion_channels", c.fusion_channels)
      .add("residual_blocks", c.residual_blocks)
      .add("upsampling_blocks", c.upsampling_blocks)
      .add("decoder_channels", c.decoder_channels)
      .add("disparity_bins", c.disparity_bins)
      .add("output_stride", c.output_stride)
      .add("refinement_channels", c.refinement_channels)
      .add("upsampling_channels", c.upsampling_channels)
      .add("lidar_skip", c.lidar_skip)
      .add("fill_fusion_channels", c.fill_fusion_channels)
      .add("fill_levels", c.fill_levels)
      .add("validity_channels", c.validity_channels)
      .add("stereo", c.stereo)
      .choice("lidar_conv", c.lidar_conv,
              {{LidarConv::regular, toString(LidarConv::regular)},
               {LidarConv::sparse_invariant, toString(LidarConv::sparse_invariant)}})
      .add("d_max", c.d_max)
      .add("leaky_relu_slope", c.leaky_relu_slope);
  return f;
}
// Read only: the fields of a const config are never written through.
util::options::Fields fields(const ModelConfig& c) { return fields(const_cast<ModelConfig&>(c)); }

void require(bool ok, const std::string& what) { util::options::require(ok, "model config", what); }

bool allPositive(const std::vector<int>& v) {
  for (int x : v)
    if (x <= 0) return false;
  return true;
}

}  // namespace

const char* toString(LidarConv v) { return v == LidarConv::regular ? "regular" : "sparse_invariant"; }
const char* toString(Backbone v) { return v == Backbone::resnet50 ? "resnet50" : "resnet18"; }

void ModelConfig::validate() const {
  require(stem_channels > 0, "stem_channels must be > 0");
  require(stage_channels.size() == 2 && allPositive(stage_channels),
          "stage_channels must hold two widths > 0 (the 1/4 and the 1/8 stage)");
  require(stage_blocks.size() == 2 && allPositive(stage_blocks), "stage_blocks must hold two counts > 0");
  if (backbone == Backbone::resnet50)
    require(stage_channels[0] % 4 == 0 && stage_channels[1] % 4 == 0,
            "stage_channels must be multiples of 4 for resnet50 bottlenecks (expansion 4)");
  require(feature_channels > 0 && transform_channels > 0 && context_channels > 0 && fusion_channels > 0,
          "feature/transform/context/fusion_channels must be > 0");
  require(feature_stride == 8, "feature_stride must be 8 (conv1/2, max-pool/2, stage 2/2)");
  require(max_displacement >= 1, "max_displacement must be >= 1");
  require(!psp_bins.empty() && allPositive(psp_bins), "psp_bins must be a non-empty list of sizes > 0");
  require(residual_blocks >= 1, "residual_blocks must be >= 1");
  require(output_stride == 1 || output_stride == 2 || output_stride == 4,
          "output_stride must be 1, 2 or 4");
  int doublings = 0;
  for (int s = feature_stride; s > output_stride; s /= 2) ++doublings;
  require(upsampling_blocks >= doublings, "upsampling_blocks must be >= " + std::to_string(doublings) +
                                              " to reach 1/" + std::to_string(output_stride) + " from 1/8");
  require(static_cast<int>(decoder_channels.size()) == upsampling_blocks && allPositive(decoder_channels),
          "decoder_channels must hold one width > 0 per upsampling block (" + std::to_string(upsampling_blocks) + ")");
  require(disparity_bins >= 2, "disparity_bins must be >= 2");
  require(refinement_channels >= 0, "refinement_channels must be >= 0 (0: no refinement)");
  require(upsampling_channels >= 0, "upsampling_channels must be >= 0 (0: bilinear)");
  require(fill_fusion_channels >= 0, "fill_fusion_channels must be >= 0 (0: no fill fusion)");
  require(validity_channels >= 0, "validity_channels must be >= 0 (0: no validity head)");
  require(fill_levels >= 0 && fill_levels <= 10, "fill_levels must be in 0..10 (distances to a return up to 2^fill_levels px)");
  require(!lidar_skip || lidar_conv == LidarConv::regular, "lidar_skip needs lidar_conv: regular");
  require(d_max > 0.f, "d_max must be > 0 [m]");
  require(leaky_relu_slope >= 0.f && leaky_relu_slope < 1.f, "leaky_relu_slope must be in [0, 1)");
}

std::string ModelConfig::differences(const ModelConfig& other) const {
  std::string out;
  for (const auto& d : util::options::differences(fields(*this), fields(other)))
    out += (out.empty() ? "" : ", ") + d.key + "=" + d.mine + " vs " + d.theirs;
  return out;
}

std::string ModelConfig::toYaml() const { return util::options::writeYaml(fields(*this)); }

ModelConfig ModelConfig::fromNode(const YAML::Node& node, const std::string& source) {
  if (!node.IsMap()) throw std::invalid_argument(source + ": expected a map of model fields");
  return fromYaml(YAML::Dump(node), source);
}

ModelConfig ModelConfig::fromYaml(const std::string& text, const std::string& source) {
  ModelConfig c;
  util::options::readYaml(text, fields(c), source);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

ModelConfig loadModelConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read model config " + path);
  std::stringstream text;
  text << in.rdbuf();
  return ModelConfig::fromYaml(text.str(), path);
}

void saveModelConfig(const ModelConfig& config, const std::string& path) {
  const std::string yaml = config.toYaml();
  try {
    util::writeFileAtomically(path, yaml);  // never through a planted link, whole or not at all
  } catch (const util::FileWriteError& e) {
    throw std::runtime_error(std::string("cannot write model config: ") + e.what());
  }
}

}  // namespace listereo::net
