#include "io/memory.h"

#include <cstdint>
#include <cstdlib>

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

namespace hevsim::io {

void populate_pages(void* p, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_POPULATE_WRITE);
#else
  (void)p;
  (void)bytes;
#endif
}

void keep_heap(std::size_t prefault_bytes) {
  // Blocks up to 32 MB from the heap, not from mappings of their own that free() returns; the
  // heap's free top kept up to 256 MB.
  (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);
  (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
  void* volatile block = std::malloc(prefault_bytes);  // volatile: the pair is not elided
  if (block != nullptr) populate_pages(block, prefault_bytes);
  std::free(block);
}

}  // namespace hevsim::io
