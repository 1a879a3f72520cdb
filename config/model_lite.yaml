# LiStereo lite: every component of the paper's network, smaller, for a CPU (docs/network.md says
# what each choice costs). Target: <= 250 ms per 1242x375 KITTI frame on 2 cores (docs/BENCHMARKS.md, "Network").
name: lite
backbone: resnet18            # basic blocks (3x3, 3x3)
stem_channels: 16
stage_channels: [16, 32]
stage_blocks: [2, 2]
feature_channels: 32
feature_stride: 8
max_displacement: 24          # the full 0..192 px range, as in the paper
transform_channels: 32
psp_bins: [1, 2, 3, 6]
context_channels: 32
fusion_channels: 64
residual_blocks: 6
upsampling_blocks: 4          # 1/8 -> 1/4, then three refinements at 1/4
decoder_channels: [32, 32, 32, 32]
disparity_bins: 49            # 0..192 px in 4 px steps (1 px steps at 1/4 scale)
output_stride: 4              # distribution at 1/4 resolution, disparity upsampled bilinearly
refinement_channels: 0        # 32: a residual refinement at 1/4 that sees the LiDAR (not in the paper; docs/network.md):
                              # a better network alone, a worse one anchored, in a 60-min run (docs/experiments.md)
upsampling_channels: 0        # 32: learned convex upsampling from 1/4 instead of bilinear (not in the paper;
                              # docs/network.md): better at 10-40 m, worse at 40-80 m in a 60-min run
lidar_skip: false             # true: the LiDAR branch's 1/4 features join the decoder's 1/4 skip (not in the paper):
                              # a slightly better network alone, a worse one anchored, in a 60-min run
fill_fusion_channels: 16      # a full-resolution choice, per pixel, between the network's disparity, the nearest fill
                              # and IP-Basic (not in the paper; docs/network.md "Fill fusion"); 0: the paper's output
fill_levels: 6                # the fill fusion tells distances to a return apart up to 64 px
validity_channels: 0          # > 0: a head predicting P(|error| < max(1 m, 5 %)) as the confidence (not in the
                              # paper; docs/network.md "Confidence"); 0: the depth spread, as the shipped model
stereo: true
lidar_conv: regular
d_max: 100.0
leaky_relu_slope: 0.2
