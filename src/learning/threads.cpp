#include "threads.hpp"

#include <dlfcn.h>
#include <malloc.h>

#include <torch/torch.h>

namespace opapack::learning {

void set_compute_threads(int threads) {
  using SetThreads = void (*)(int);
  if (void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads"); symbol != nullptr) {
    reinterpret_cast<SetThreads>(symbol)(1);
  }
  torch::set_num_threads(threads);
}

void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's upper limit on 64-bit
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace opapack::learning
