#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <system_error>
#include <thread>
#include <vector>

namespace sky {

int availableThreads() {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  return 1;
#else
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
#endif
}

int workerCount(int count, int threads) { return std::max(1, std::min(threads, count)); }

// Method: a shared atomic counter hands out indices one at a time (parts differ a lot in cost, so fixed
// blocks would leave threads idle); the calling thread works too, then joins the others.
void parallelForWorkers(int count, int threads, const std::function<void(int, int)>& body) {
  const int workers = workerCount(count, threads);
  if (workers <= 1) {
    for (int i = 0; i < count; ++i) body(i, 0);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) body(i, worker);
  };
  std::vector<std::thread> helpers;
  helpers.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) {
#if defined(__cpp_exceptions)
    // A thread the system will not start (a limit on processes, say) leaves its share to the others.
    try {
      helpers.emplace_back(work, w);
    } catch (const std::system_error&) {
      break;
    }
#else
    helpers.emplace_back(work, w);
#endif
  }
  work(0);
  for (std::thread& helper : helpers) helper.join();
}

void parallelFor(int count, int threads, const std::function<void(int)>& body) {
  parallelForWorkers(count, threads, [&](int index, int) { body(index); });
}

}  // namespace sky
