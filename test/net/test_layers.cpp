// The building blocks: correlation, soft argmax, depth, confidence, sparse convolution, init, shapes.
#include <gtest/gtest.h>

#include "listereo/net/correlation.h"
#include "listereo/net/decoder.h"
#include "listereo/net/disparity_regression.h"
#include "listereo/net/layers.h"
#include "listereo/net/profiler.h"
#include "listereo/net/pyramid_pooling.h"
#include "net_test_utils.h"

using namespace listereo::net;

TEST(CorrelationLayer, MatchesThePerPixelDefinition) {
  torch::manual_seed(1);
  const int64_t C = 5, h = 3, w = 9, D = 4;
  const torch::Tensor left = torch::randn({2, C, h, w}), right = torch::randn({2, C, h, w});
  CorrelationLayer corr(D);
  const torch::Tensor out = corr->forward(left, right);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{2, D + 1, h, w}));
  auto l = left.accessor<float, 4>(), r = right.accessor<float, 4>();
  auto o = out.accessor<float, 4>();
  for (int64_t b = 0; b < 2; ++b)
    for (int64_t d = 0; d <= D; ++d)
      for (int64_t y = 0; y < h; ++y)
        for (int64_t x = 0; x < w; ++x) {
          double expected = 0;
          if (x - d >= 0) {
            for (int64_t c = 0; c < C; ++c) expected += l[b][c][y][x] * r[b][c][y][x - d];
            expected /= C;
          }
          ASSERT_NEAR(o[b][d][y][x], expected, 1e-5) << "b" << b << " d" << d << " y" << y << " x" << x;
        }
}

TEST(CorrelationLayer, PeaksAtTheShiftOfTheRightFeatures) {
  torch::manual_seed(2);
  const int64_t shift = 3;
  const torch::Tensor wide = torch::randn({1, 16, 4, 24 + shift});
  const torch::Tensor left = wide.narrow(3, 0, 24), right = wide.narrow(3, shift, 24);  // right(x) = left(x + shift)
  const torch::Tensor out = CorrelationLayer(6)->forward(left, right);
  // Where x - d stays inside, the best displacement is the shift.
  const torch::Tensor best = out.narrow(3, 6, 24 - 6).argmax(1);
  EXPECT_TRUE((best == shift).all().item<bool>()) << best;
}

TEST(DisparityRegression, SoftArgmaxOfOneHotIsThatDisparity) {
  ModelConfig c;  // 193 bins, 1 px apart
  const torch::Tensor bins = disparityBins(c);
  ASSERT_EQ(bins.size(0), 193);
  for (int k : {0, 1, 57, 192}) {
    torch::Tensor p = torch::zeros({1, 193, 2, 3});
    p.select(1, k).fill_(1.0);
    const torch::Tensor d = softArgmax(p, bins);
    EXPECT_TRUE(torch::allclose(d, torch::full({1, 1, 2, 3}, static_cast<float>(k)))) << k;
  }
  // Coarser bins (the lite model): bin k is k * 4 px.
  c.disparity_bins = 49;
  torch::Tensor p = torch::zeros({1, 49, 1, 1});
  p[0][10] = 1.0;
  EXPECT_FLOAT_EQ(softArgmax(p, disparityBins(c)).item<float>(), 40.f);
}

TEST(DisparityRegression, DepthIsFocalBaselineOverDisparity) {
  const torch::Tensor disparity = torch::tensor({10.f, 40.f, 0.f, 2.f}).view({2, 1, 1, 2});
  const torch::Tensor fb = torch::tensor({400.f, 200.f});
  const torch::Tensor depth = disparityToDepth(disparity, fb, 100.0);
  EXPECT_FLOAT_EQ(depth[0][0][0][0].item<float>(), 40.f);  // 400 / 10
  EXPECT_FLOAT_EQ(depth[0][0][0][1].item<float>(), 10.f);  // 400 / 40
  EXPECT_FLOAT_EQ(depth[1][0][0][0].item<float>(), 100.f);  // d = 0: clamped at d_max
  EXPECT_FLOAT_EQ(depth[1][0][0][1].item<float>(), 100.f);  // 200 / 2 = d_max exactly
}

TEST(DisparityRegression, SparseDepthInversion) {
  const torch::Tensor d = torch::tensor({0.f, 5.f, 99.f, 150.f}).view({1, 1, 1, 4});
  const torch::Tensor inv = invertSparseDepth(d, 100.0);
  EXPECT_TRUE(torch::allclose(inv, torch::tensor({0.f, 95.f, 1.f, 0.f}).view({1, 1, 1, 4})));
}

TEST(SparseConv, AveragesOnlyValidInputsWhateverTheDensity) {
  SparseConv conv(1, 1, 3, 1, /*activation=*/false, 0.2f);
  {
    torch::NoGradGuard g;
    conv->conv->weight.fill_(1.0);
  }
  torch::manual_seed(3);
  for (double density : {0.05, 0.3, 1.0}) {
    const torch::Tensor mask = (torch::rand({1, 1, 20, 20}) < density).to(torch::kFloat32);
    const torch::Tensor x = mask * 7.0 + (1 - mask) * 123.0;  // invalid pixels hold garbage
    const auto [y, m] = conv->forward(x, mask);
    const torch::Tensor valid = m > 0;
    ASSERT_GT(valid.sum().item<int64_t>(), 0);
    EXPECT_TRUE(torch::allclose(y.masked_select(valid), torch::full({valid.sum().item<int64_t>()}, 7.f), 1e-4))
        << density;
    // The output mask is the dilation of the input mask.
    EXPECT_TRUE(torch::equal(m, torch::max_pool2d(mask, 3, 1, 1)));
  }
}

TEST(Init, TruncatedNormalStaysWithinTwoSigma) {
  torch::manual_seed(4);
  torch::Tensor t = torch::empty({100000});
  truncatedNormal_(t, 0.5);
  EXPECT_LE(t.abs().max().item<float>(), 1.0 + 1e-6);
  EXPECT_NEAR(t.mean().item<float>(), 0.0, 0.01);
  EXPECT_NEAR(t.std().item<float>(), 0.5 * 0.8796, 0.01);  // std of N(0,1) truncated at +-2: 0.8796
}

TEST(Init, ConvolutionsGetHeScaledTruncatedWeights) {
  torch::manual_seed(5);
  ResidualUnit unit(64, bottleneckLayout(256), 2, 0.2f);
  initialiseWeights(*unit);
  for (const auto& m : unit->modules(false)) {
    if (auto* conv = m->as<torch::nn::Conv2dImpl>()) {
      const double std = std::sqrt(2.0 / conv->weight[0].numel());
      EXPECT_LE(conv->weight.abs().max().item<double>(), 2 * std + 1e-6);
      EXPECT_NEAR(conv->weight.std().item<double>(), 0.8796 * std, 0.15 * std);
    }
  }
}

TEST(Blocks, ShapesAndStrides) {
  torch::manual_seed(6);
  const torch::Tensor x = torch::randn({2, 16, 16, 24});
  EXPECT_EQ(ResidualUnit(16, basicBlockLayout(32), 2, 0.2f)->forward(x).sizes(), (std::vector<int64_t>{2, 32, 8, 12}));
  EXPECT_EQ(ResidualUnit(16, bottleneckLayout(64), 1, 0.2f)->forward(x).sizes(), (std::vector<int64_t>{2, 64, 16, 24}));
  EXPECT_EQ(ResidualUnit(16, threeDeepLayout(16), 1, 0.2f)->forward(x).sizes(), x.sizes());
  EXPECT_EQ(PyramidPooling(16, std::vector<int>{1, 2, 3, 6}, 8, 0.2f)->forward(x).sizes(), (std::vector<int64_t>{2, 8, 16, 24}));
}

TEST(Decoder, ReachesTheOutputStrideWithTheSkips) {
  ModelConfig c;
  c.stem_channels = 4;
  c.stage_channels = {8, 8};
  c.decoder_channels = {6, 5, 4, 3};
  const DecoderSkips skips{torch::randn({1, 8, 8, 16}), torch::randn({1, 4, 16, 32}), torch::randn({1, 3, 32, 64})};
  Decoder paper(c, 10);
  EXPECT_EQ(paper->skip_scale, (std::vector<int>{4, 2, 1, 0}));
  EXPECT_EQ(paper->forward(torch::randn({1, 10, 4, 8}), skips).sizes(), (std::vector<int64_t>{1, 3, 32, 64}));
  c.output_stride = 4;
  Decoder quarter(c, 10);
  EXPECT_EQ(quarter->skip_scale, (std::vector<int>{4, 0, 0, 0}));
  EXPECT_EQ(quarter->forward(torch::randn({1, 10, 4, 8}), skips).sizes(), (std::vector<int64_t>{1, 3, 8, 16}));
}

TEST(Profiler, CountsConvolutionMacsFromShapes) {
  ConvLayer conv(ConvSpec{3, 8, 3, 2, true, true, 0.2f});
  const torch::Tensor x = torch::randn({2, 3, 10, 12});
  torch::NoGradGuard g;
  ForwardProfiler profiler;
  {
    StageScope scope("conv");
    conv->forward(x);
  }
  ASSERT_EQ(profiler.stages().size(), 1u);
  EXPECT_EQ(profiler.stages()[0].name, "conv");
  EXPECT_DOUBLE_EQ(profiler.stages()[0].macs, 2.0 * 8 * 5 * 6 * (3 * 3 * 3));  // outputs x (in * kh * kw)
  EXPECT_EQ(profiler.stages()[0].calls, 1);
  conv->forward(x);  // outside any stage
  EXPECT_DOUBLE_EQ(profiler.totalMacs(), 2 * 2.0 * 8 * 5 * 6 * 27);
}

TEST(ConvLayer, FoldedBatchNormIsTheSameFunctionInEvalMode) {
  torch::manual_seed(3);
  ConvLayer layer(ConvSpec{8, 16, 3, 2, true, true, 0.2f});
  {
    torch::NoGradGuard no_grad;  // statistics and affine far from the identity, as after training
    layer->bn->running_mean.uniform_(-1, 1);
    layer->bn->running_var.uniform_(0.1, 3);
    layer->bn->weight.uniform_(0.5, 2);
    layer->bn->bias.uniform_(-1, 1);
  }
  layer->eval();
  const torch::Tensor x = torch::randn({2, 8, 13, 17});
  torch::NoGradGuard no_grad;
  const torch::Tensor reference = layer->forward(x);
  layer->foldBatchNorm();
  EXPECT_FALSE(layer->bn);
  EXPECT_EQ(layer->named_children().size(), 1u) << "only the convolution is left";
  EXPECT_TRUE(layer->conv->bias.defined());
  const torch::Tensor folded = layer->forward(x);
  EXPECT_TRUE(torch::allclose(folded, reference, 1e-4, 1e-5))
      << "max difference " << (folded - reference).abs().max().item<float>();
  // Channels-last in, channels-last out: the layout the Engine runs.
  const torch::Tensor nhwc = layer->forward(x.contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_TRUE(nhwc.is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_TRUE(torch::allclose(nhwc, reference, 1e-4, 1e-5));
  layer->foldBatchNorm();  // nothing left to fold: a no-op
  EXPECT_TRUE(torch::allclose(layer->forward(x), reference, 1e-4, 1e-5));
}

TEST(CorrelationLayer, ChannelsLastFeaturesGiveTheSameChannelsLastVolume) {
  torch::manual_seed(4);
  CorrelationLayer corr(6);
  const torch::Tensor l = torch::randn({1, 8, 5, 19}), r = torch::randn({1, 8, 5, 19});
  const torch::Tensor nchw = corr->forward(l, r);
  const torch::Tensor nhwc = corr->forward(l.contiguous(torch::MemoryFormat::ChannelsLast),
                                           r.contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_TRUE(nhwc.is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_TRUE(torch::allclose(nhwc, nchw, 1e-5, 1e-6));
}

// An image of 8x8 px or less gives 1x1 features: such a tensor is contiguous in both layouts and
// reports ChannelsLast, and the layer's layout branch called itself until the stack overflowed.
TEST(CorrelationLayer, FeaturesContiguousInBothLayoutsDoNotRecurse) {
  torch::manual_seed(5);
  CorrelationLayer corr(3);
  for (const auto& shape : {std::vector<int64_t>{1, 8, 1, 1}, {2, 8, 1, 1}, {1, 1, 4, 6}, {1, 8, 1, 7}}) {
    const torch::Tensor l = torch::randn(shape).contiguous(torch::MemoryFormat::ChannelsLast);
    const torch::Tensor r = torch::randn(shape).contiguous(torch::MemoryFormat::ChannelsLast);
    const torch::Tensor volume = corr->forward(l, r);
    EXPECT_TRUE(torch::allclose(volume, corr->forward(l.contiguous(), r.contiguous()), 1e-5, 1e-6));
    EXPECT_EQ(volume.size(1), 4);
  }
}

// The ops between the convolutions of the forward keep NHWC inputs NHWC (else each convolution after
// them would reorder its input back): what docs/development.md, "Performance: layout, precision, threads" states.
TEST(ChannelsLast, EveryOpBetweenTheConvolutionsKeepsIt) {
  namespace F = torch::nn::functional;
  const auto cl = torch::MemoryFormat::ChannelsLast;
  const torch::Tensor x = torch::randn({1, 16, 12, 20}).contiguous(cl);
  auto keeps = [&](const torch::Tensor& y, const char* what) {
    EXPECT_TRUE(y.is_contiguous(cl) && !y.is_contiguous()) << what;
  };
  keeps(F::max_pool2d(x, F::MaxPool2dFuncOptions(3).stride(2).padding(1)), "max_pool2d");
  keeps(F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions(6)), "adaptive_avg_pool2d");
  keeps(F::interpolate(x, F::InterpolateFuncOptions().size(std::vector<int64_t>{24, 40}).mode(torch::kBilinear)
                              .align_corners(false)),
        "bilinear interpolate");
  keeps(torch::cat({x, x}, 1), "cat");
  keeps(x + x, "residual sum");
  keeps(F::leaky_relu(x.clone(), F::LeakyReLUFuncOptions().negative_slope(0.2).inplace(true)), "LeakyReLU");
  keeps(PyramidPooling(16, std::vector<int>{1, 2, 3, 6}, 8, 0.2f)->forward(x), "pyramid pooling");
}
