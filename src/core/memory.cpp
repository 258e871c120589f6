#include "core/memory.h"

#include <cstdlib>  // defines __GLIBC__ with the C library that is glibc

#if defined(__GLIBC__) && !defined(__EMSCRIPTEN__)
#include <malloc.h>
#endif

namespace sky {

// Method: glibc's mallopt. Setting the mapping threshold also stops glibc moving it (and the trim threshold)
// on its own as blocks are freed.
bool keepFreedMemory() {
#if defined(__GLIBC__) && !defined(__EMSCRIPTEN__)
  const bool mapped = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool trimmed = mallopt(M_TRIM_THRESHOLD, 256 << 20) == 1;
  return mapped && trimmed;
#else
  return false;
#endif
}

}  // namespace sky
