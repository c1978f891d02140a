#include "study/worker_threads.hpp"

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace hpsim::study_detail {

void run_on_threads(int threads, const std::function<void()>& worker,
                    const std::function<void()>& report) {
  std::mutex mutex;
  std::condition_variable all_done;
  std::size_t finished = 0;
  auto counted = [&] {
    worker();
    const std::lock_guard lock(mutex);
    ++finished;
    all_done.notify_all();
  };
  std::vector<std::thread> started;
  for (int t = 0; t < threads; ++t) {
    try {
      started.emplace_back(counted);
    } catch (const std::system_error&) {
      if (started.empty()) throw;
      break;  // the ones started take all the work
    }
  }
  {
    std::unique_lock lock(mutex);
    while (!all_done.wait_for(lock, std::chrono::milliseconds(250),
                              [&] { return finished == started.size(); })) {
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (std::thread& thread : started) thread.join();
}

}  // namespace hpsim::study_detail
