#pragma once
// Memory the process is about to write, faulted in at once. On the virtual machines hevsim is
// run on, a page fault costs 15-40 us, while the kernel populates pages asked for in one call
// at about 1 us a page (bench/README.md): a run that writes a 4 MB time series takes about a
// thousand faults, some 20 ms, as long as the run itself.
#include <cstddef>

namespace hevsim::io {

// Faults in the whole pages of [p, p + bytes) for writing. A hint: where the kernel cannot,
// nothing happens (the pages fault in as they are written).
void populate_pages(void* p, std::size_t bytes);

// At the start of a process that runs the simulator (the command line, the benchmarks): malloc
// keeps the memory that runs free for the runs that follow (a sweep, a benchmark's
// iterations), rather than returning it and faulting it in again; and `prefault_bytes` of
// heap are populated for the loading of the first vehicle.
void keep_heap(std::size_t prefault_bytes);

}  // namespace hevsim::io
