// How a native process hands freed memory back to the system. The pieces stage allocates and frees tens of
// megabytes per run (search trees, slices, strips); by default glibc returns large blocks and the heap's
// free top to the system at once, so the next run touches fresh pages again, each a page fault (on the
// virtual machines this was measured on, about 3,600 faults and 30 ms of CPU per koala run of the stage).
#pragma once

namespace sky {

// Keeps memory freed by the process for its own reuse: blocks under 32 MB come from the heap (not mapped
// one by one) and the heap's free top is kept up to 256 MB. For native programs that run stages repeatedly
// (the CLI, the benchmarks); returns whether the allocator took the settings (false where it has none to
// take: not glibc, or WebAssembly, whose heap only grows). Call once, early, before threads start.
bool keepFreedMemory();

}  // namespace sky
