// Parallel loops for the core's independent pieces of work (the parts of a band, the samples of a measure).
// In: a count and a body; out: the body run once for each index. Natively on std::threads; in a wasm build
// without threads, in order on the calling thread. Results must not depend on the thread count: each body
// writes only to its own slot, and the caller combines the slots in index order.
#pragma once

#include <functional>
#include <thread>

namespace sky {

// How many threads the core may use here: the machine's hardware threads natively (at least 1), 1 in a
// WebAssembly build without pthreads (where no thread can be started).
int availableThreads();

// Runs `body(i)` for every i in [0, count), each once, on up to `threads` threads (the calling thread is one
// of them) taking the next index as they finish. `threads` ≤ 1, or count ≤ 1: in order on the calling thread.
void parallelFor(int count, int threads, const std::function<void(int)>& body);

// The same, telling each call which of the `workerCount(count, threads)` workers runs it (0 is the calling
// thread), so a body can use scratch space of its worker's own.
int workerCount(int count, int threads);
void parallelForWorkers(int count, int threads, const std::function<void(int index, int worker)>& body);

// Starts `work` on a thread of its own in `thread`; false (nothing started, `thread` left as it was) where
// the system will not start one (a limit on processes, or a wasm build without threads). The caller joins it.
bool startThread(std::thread& thread, std::function<void()> work);

}  // namespace sky
