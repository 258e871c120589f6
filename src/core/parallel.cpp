#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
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

bool startThread(std::thread& thread, std::function<void()> work) {
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
  (void)thread;
  (void)work;
  return false;
#elif defined(__cpp_exceptions)
  try {
    thread = std::thread(std::move(work));
    return true;
  } catch (const std::system_error&) {
    return false;
  }
#else
  thread = std::thread(std::move(work));
  return true;
#endif
}

namespace {

// Starts the helpers of one loop and joins them: the fallback when the pool is in use (a loop inside a loop,
// or loops on two threads at once) or when the pool could not start its threads.
void runOnNewThreads(int count, int workers, const std::function<void(int, int)>& body) {
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int i = next.fetch_add(1); i < count; i = next.fetch_add(1)) body(i, worker);
  };
  std::vector<std::thread> helpers;
  helpers.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) {
    // A thread the system will not start (a limit on processes, say) leaves its share to the others.
    std::thread helper;
    if (!startThread(helper, [&work, w]() { work(w); })) break;
    helpers.push_back(std::move(helper));
  }
  work(0);
  for (std::thread& helper : helpers) helper.join();
}

// Threads kept waiting for the next loop, so a loop costs a wake-up instead of starting and joining threads
// (a stage runs a few hundred loops). One loop at a time; the calling thread works too. Made on first use and
// never destroyed (its threads wait until the process ends).
class Pool {
 public:
  static Pool* instance() {
    static Pool* pool = new Pool(availableThreads() - 1);
    return pool;
  }
  // Runs the loop on the caller and up to workers − 1 of the pool's threads; false (nothing run) when the
  // pool is running another loop.
  bool run(int count, int workers, const std::function<void(int, int)>& body) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (busy_ || threads_.empty()) return false;
      busy_ = true;
      body_ = &body;
      count_ = count;
      next_.store(0);
      wanted_ = std::min(workers - 1, static_cast<int>(threads_.size()));
      joined_ = 0;
      ++generation_;
    }
    wake_.notify_all();
    work(0);
    std::unique_lock<std::mutex> lock(mutex_);
    wanted_ = joined_;  // the work is handed out: a helper waking only now stays out
    finished_.wait(lock, [&] { return active_ == 0; });
    body_ = nullptr;
    busy_ = false;
    return true;
  }

 private:
  explicit Pool(int helpers) {
    for (int h = 0; h < helpers; ++h) {
      std::thread helper;
      if (!startThread(helper, [this] { serve(); })) break;
      threads_.push_back(std::move(helper));
    }
    for (std::thread& thread : threads_) thread.detach();
  }
  void work(int worker) {
    for (int i = next_.fetch_add(1); i < count_; i = next_.fetch_add(1)) (*body_)(i, worker);
  }
  void serve() {
    long seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      if (joined_ >= wanted_) continue;
      const int worker = ++joined_;
      ++active_;
      lock.unlock();
      work(worker);
      lock.lock();
      if (--active_ == 0) finished_.notify_one();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> threads_;
  const std::function<void(int, int)>* body_ = nullptr;
  int count_ = 0, wanted_ = 0, joined_ = 0, active_ = 0;
  std::atomic<int> next_{0};
  long generation_ = 0;
  bool busy_ = false;
};

}  // namespace

// Method: a shared atomic counter hands out indices one at a time (parts differ a lot in cost, so fixed
// blocks would leave threads idle); the calling thread works too, with threads of a pool kept waiting between
// loops (or started for the loop when the pool is in use).
void parallelForWorkers(int count, int threads, const std::function<void(int, int)>& body) {
  const int workers = workerCount(count, threads);
  if (workers <= 1) {
    for (int i = 0; i < count; ++i) body(i, 0);
    return;
  }
  if (Pool::instance()->run(count, workers, body)) return;
  runOnNewThreads(count, workers, body);
}

void parallelFor(int count, int threads, const std::function<void(int)>& body) {
  parallelForWorkers(count, threads, [&](int index, int) { body(index); });
}

}  // namespace sky
