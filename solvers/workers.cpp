#include "stickslip/workers.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace stickslip {

int run_workers(int n, int threads, const std::function<bool(int, const std::atomic<bool>&)>& task,
                const std::function<bool(int)>& go_on) {
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::exception_ptr failure;
  std::mutex mutex;  // guards failure and finished
  std::condition_variable changed;
  int finished = 0;  // workers done
  auto work = [&] {
    try {
      for (int i; !stop && (i = next++) < n;)
        if (task(i, stop)) ++done;
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
    const std::lock_guard<std::mutex> lock(mutex);
    ++finished;
    changed.notify_one();
  };
  const int workers = std::min(n, threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 0; t < workers; ++t) pool.emplace_back(work);
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (finished < workers) {
      if (changed.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished == workers; })) break;
      lock.unlock();
      if (!stop && !go_on(done)) stop = true;
      lock.lock();
    }
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return done;
}

}  // namespace stickslip
