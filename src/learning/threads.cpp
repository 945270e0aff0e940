#include "threads.hpp"

#include <dlfcn.h>

#include <torch/torch.h>

namespace opapack::learning {

void set_compute_threads(int threads) {
  using SetThreads = void (*)(int);
  if (void* symbol = dlsym(RTLD_DEFAULT, "openblas_set_num_threads"); symbol != nullptr) {
    reinterpret_cast<SetThreads>(symbol)(1);
  }
  torch::set_num_threads(threads);
}

}  // namespace opapack::learning
