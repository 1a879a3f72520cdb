#include "listereo/net/model_config.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace listereo::net {
namespace {

// One list of fields drives parsing, writing and comparison, so they cannot drift apart.
template <class Config, class F>
void forEachField(Config& c, F&& f) {
  f("name", c.name);
  f("backbone", c.backbone);
  f("stem_channels", c.stem_channels);
  f("stage_channels", c.stage_channels);
  f("stage_blocks", c.stage_blocks);
  f("feature_channels", c.feature_channels);
  f("feature_stride", c.feature_stride);
  f("max_displacement", c.max_displacement);
  f("transform_channels", c.transform_channels);
  f("psp_bins", c.psp_bins);
  f("context_channels", c.context_channels);
  f("fusion_channels", c.fusion_channels);
  f("residual_blocks", c.residual_blocks);
  f("upsampling_blocks", c.upsampling_blocks);
  f("decoder_channels", c.decoder_channels);
  f("disparity_bins", c.disparity_bins);
  f("output_stride", c.output_stride);
  f("refinement_channels", c.refinement_channels);
  f("upsampling_channels", c.upsampling_channels);
  f("lidar_skip", c.lidar_skip);
  f("fill_fusion_channels", c.fill_fusion_channels);
  f("fill_levels", c.fill_levels);
  f("stereo", c.stereo);
  f("lidar_conv", c.lidar_conv);
  f("d_max", c.d_max);
  f("leaky_relu_slope", c.leaky_relu_slope);
}

Backbone parseBackbone(const std::string& s) {
  if (s == "resnet50") return Backbone::resnet50;
  if (s == "resnet18") return Backbone::resnet18;
  throw std::invalid_argument("'" + s + "' is not a backbone (resnet50 | resnet18)");
}

LidarConv parseLidarConv(const std::string& s) {
  if (s == "regular") return LidarConv::regular;
  if (s == "sparse_invariant") return LidarConv::sparse_invariant;
  throw std::invalid_argument("'" + s + "' is not a lidar_conv (regular | sparse_invariant)");
}

template <class T>
void parse(const YAML::Node& n, T& out) {
  out = n.as<T>();
}
void parse(const YAML::Node& n, Backbone& out) { out = parseBackbone(n.as<std::string>()); }
void parse(const YAML::Node& n, LidarConv& out) { out = parseLidarConv(n.as<std::string>()); }

template <class T>
void emit(YAML::Emitter& e, const T& v) {
  e << v;
}
void emit(YAML::Emitter& e, const std::vector<int>& v) { e << YAML::Flow << v; }
void emit(YAML::Emitter& e, Backbone v) { e << toString(v); }
void emit(YAML::Emitter& e, LidarConv v) { e << toString(v); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("model config: " + what);
}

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
  require(fill_levels >= 0 && fill_levels <= 10, "fill_levels must be in 0..10 (cells up to 2^fill_levels px)");
  require(!lidar_skip || lidar_conv == LidarConv::regular, "lidar_skip needs lidar_conv: regular");
  require(d_max > 0.f, "d_max must be > 0 [m]");
  require(leaky_relu_slope >= 0.f && leaky_relu_slope < 1.f, "leaky_relu_slope must be in [0, 1)");
}

std::string ModelConfig::differences(const ModelConfig& other) const {
  std::vector<std::string> mine, theirs;
  forEachField(*this, [&](const char* key, const auto& v) {
    YAML::Emitter e;
    emit(e, v);
    mine.push_back(std::string(key) + "=" + e.c_str());
  });
  forEachField(other, [&](const char* key, const auto& v) {
    YAML::Emitter e;
    emit(e, v);
    theirs.push_back(std::string(key) + "=" + e.c_str());
  });
  std::string out;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (mine[i] == theirs[i]) continue;
    if (!out.empty()) out += ", ";
    out += mine[i] + " vs " + theirs[i].substr(theirs[i].find('=') + 1);
  }
  return out;
}

std::string ModelConfig::toYaml() const {
  YAML::Emitter e;
  e << YAML::BeginMap;
  forEachField(*this, [&](const char* key, const auto& v) {
    e << YAML::Key << key << YAML::Value;
    emit(e, v);
  });
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

ModelConfig ModelConfig::fromNode(const YAML::Node& node, const std::string& source) {
  if (!node.IsMap()) throw std::invalid_argument(source + ": expected a map of model fields");
  ModelConfig c;
  std::set<std::string> known;
  forEachField(c, [&](const char* key, auto& v) {
    known.insert(key);
    const YAML::Node n = node[key];
    if (!n) return;
    try {
      parse(n, v);
    } catch (const std::exception& e) {
      throw std::invalid_argument(source + ": field '" + key + "': " + e.what());
    }
  });
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!known.count(key)) throw std::invalid_argument(source + ": unknown field '" + key + "'");
  }
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

ModelConfig ModelConfig::fromYaml(const std::string& text, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(source + ": not valid YAML: " + e.what());
  }
  return fromNode(node, source);
}

ModelConfig loadModelConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read model config " + path);
  std::stringstream text;
  text << in.rdbuf();
  return ModelConfig::fromYaml(text.str(), path);
}

void saveModelConfig(const ModelConfig& config, const std::string& path) {
  std::ofstream out(path);
  out << config.toYaml();
  if (!out) throw std::runtime_error("cannot write model config " + path);
}

}  // namespace listereo::net
