#pragma once
/// @file Keeps the activations' memory in the process between forward passes.
///
/// A full-size forward pass allocates and frees tens of buffers of 1-60 MB. glibc's malloc
/// serves the large ones with mmap and gives the rest back with trim, so every frame the kernel
/// maps and zeroes them again: on the 2-core test VM this doubled the lite model's time per
/// 1242x375 frame (250 ms instead of 110 ms, docs/experiments.md, "The allocator"). Fixing the mmap threshold at
/// its maximum (32 MB) and not trimming keeps them in the heap for the next frame.

namespace listereo::net {

/// Process-wide (mallopt): call once before the first forward pass. Idempotent; a no-op
/// outside glibc. The resident memory then stays at its peak instead of falling between frames.
void keepFreedMemoryForReuse();

}  // namespace listereo::net
