#pragma once
// Thread settings shared by inference and training (internal).

namespace opapack::learning {

/// Sets LibTorch's intra-op threads and pins OpenBLAS to one thread: Debian's LibTorch calls
/// OpenBLAS, whose own pool otherwise competes with LibTorch's and runs the training step 4x
/// slower on two cores. OpenBLAS is looked up at run time, so another BLAS works unchanged.
void set_compute_threads(int threads);

/// Keeps freed memory in the process instead of returning it to the kernel: a training step
/// allocates and frees tensors of megabytes, and glibc's default serves those with mmap, so every
/// step page-faulted and zeroed them afresh (half the step's time on two cores).
void keep_freed_memory();

}  // namespace opapack::learning
