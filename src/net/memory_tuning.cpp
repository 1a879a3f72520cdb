#include "listereo/net/memory_tuning.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace listereo::net {

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  static const bool done = [] {
    // 32 MB is the largest threshold mallopt accepts on 64-bit; setting it also stops the
    // dynamic threshold from sliding. Trimming only above 1 GiB of free heap.
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    return true;
  }();
  (void)done;
#endif
}

}  // namespace listereo::net
