# LiStereo fast: every component of the lite model (config/model_lite.yaml), smaller, for the node's `profile:=fast`
# (issue #35 [realtime]): 5.4 GFLOPs per 1242x375 KITTI frame (ForwardProfiler, 2 x MACs) against lite's 20.2.
# Same stereo range (0..192 px), same 49-bin distribution at 1/4, same fill fusion; the cuts, by what they saved:
# the fusion's residual blocks at 1/8 (6 x 64 -> 2 x 40: 10.3 -> 1.7 GFLOPs), the decoder (4 x 32 at 1/4 -> 2 x 16:
# 3.0 -> 0.5), the branches' high-resolution layers (stem 16 -> 8 at 1/2, stage1 16 -> 8 and one block per stage:
# image 3.4 -> 1.3, LiDAR 1.25 -> 0.4; thin convolutions at 1/2 and 1/4 are the slowest per GFLOP) and the fill
# fusion's weights (16 -> 12 channels at 1/2: 1.0 -> 0.6). Kept at the lite widths: the 1/8 features the
# correlation matches (32) and the transform (32), which carry the stereo at range.
name: fast
backbone: resnet18            # basic blocks (3x3, 3x3)
stem_channels: 8
stage_channels: [8, 32]
stage_blocks: [1, 1]
feature_channels: 32
feature_stride: 8
max_displacement: 24          # the full 0..192 px range, as lite
transform_channels: 32
psp_bins: [1, 2, 3, 6]
context_channels: 24
fusion_channels: 40
residual_blocks: 2
upsampling_blocks: 2          # 1/8 -> 1/4, then one refinement at 1/4
decoder_channels: [16, 16]
disparity_bins: 49            # 0..192 px in 4 px steps (1 px steps at 1/4 scale), as lite
output_stride: 4              # distribution at 1/4 resolution, disparity upsampled bilinearly
refinement_channels: 0
upsampling_channels: 0
lidar_skip: false
fill_fusion_channels: 12      # the fill fusion as lite's (nearest fill, IP-Basic, the network), narrower weights
fill_levels: 6
validity_channels: 0
stereo: true
lidar_conv: regular
d_max: 100.0
leaky_relu_slope: 0.2
