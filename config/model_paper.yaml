# LiStereo, the paper's configuration (Zhang et al.; docs/method.md lists the paper's numbers and the
# choices it leaves open, docs/network.md the shapes). Every field is in ModelConfig
# (include/listereo/net/model_config.h); a checkpoint stores the configuration it was trained with.
name: paper
backbone: resnet50            # bottlenecks (1x1, 3x3, 1x1), expansion 4
stem_channels: 64             # conv1: 7x7/2 (image), 5x5/2 (LiDAR), then 3x3/2 max-pool
stage_channels: [256, 512]    # ResNet-50 conv2_x (1/4) and conv3_x (1/8)
stage_blocks: [3, 4]
feature_channels: 256         # plain output convolution of the image and LiDAR branches
feature_stride: 8
max_displacement: 24          # correlation shifts 0..24 at 1/8 = disparities up to 192 px
transform_channels: 256
psp_bins: [1, 2, 3, 6]
context_channels: 256
fusion_channels: 256          # six residual blocks, three convolutions deep (width: our choice)
residual_blocks: 6
upsampling_blocks: 4          # 1/8 -> 1/4 -> 1/2 -> 1, then a refinement at full resolution
decoder_channels: [256, 128, 64, 32]
disparity_bins: 193           # disparities 0..192 px, one per pixel
output_stride: 1              # the distribution at full resolution
stereo: true                  # false: LiMono
lidar_conv: regular           # regular | sparse_invariant
d_max: 100.0                  # [m] depth inversion D_max - d, and the depth ceiling
leaky_relu_slope: 0.2
