#pragma once
// A small pool of worker threads for the loops that are embarrassingly
// parallel (the census, the colour classes of the preserving map, the
// setup passes over all tets). No global pool: whoever needs threads owns
// a ThreadPool for the duration of a stage and passes it down.
//
// Determinism is the caller's business and is made easy: for_chunks cuts
// [0, n) into chunks that depend on n and the grain only, never on the
// number of threads, so a body that writes one result per chunk (or per
// item) and a caller that combines them in chunk order give the same bits
// with 1 thread or 64. Which thread runs a chunk is the only thing that
// varies.
//
//   ThreadPool pool(threads);            // 0: every core this process may use
//   pool.for_chunks(n, 1024, [&](std::size_t begin, std::size_t end) { ... });

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace vsdm {

/// The cores this process may run on (sched_getaffinity where it exists,
/// else std::thread::hardware_concurrency), at least 1.
unsigned available_cores();

/// requested, or available_cores() when requested is 0.
unsigned resolve_threads(unsigned requested);

class ThreadPool {
 public:
  /// A pool that runs loops on `threads` threads in all, the caller's
  /// included (0: available_cores()). With 1 no thread is started and
  /// every loop runs inline.
  explicit ThreadPool(unsigned threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Threads taking part in a loop, the caller's included.
  unsigned size() const { return static_cast<unsigned>(workers_.size()) + 1; }

  /// Calls body(begin, end) for the chunks [0, grain), [grain, 2 grain), ...
  /// of [0, n), concurrently, and returns when all are done. An exception
  /// thrown by a body is rethrown here (that of the lowest chunk, so the
  /// same one whatever the thread count); chunks not yet started are then
  /// skipped. Not reentrant: a body must not call for_chunks on the same pool.
  void for_chunks(std::size_t n, std::size_t grain, const std::function<void(std::size_t, std::size_t)>& body);

  /// Number of chunks for_chunks(n, grain, ...) makes.
  static std::size_t chunk_count(std::size_t n, std::size_t grain) { return grain == 0 ? 0 : (n + grain - 1) / grain; }

 private:
  void worker_loop();
  void run_chunks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::size_t generation_ = 0;   // a new loop was posted
  std::size_t busy_ = 0;         // workers still in the current loop
  bool stop_ = false;
  // The current loop (valid while busy_ > 0 or the caller is in for_chunks).
  const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
  std::size_t n_ = 0, grain_ = 1, chunks_ = 0;
  std::atomic<std::size_t> next_{0};  // next chunk to hand out
  std::atomic<bool> failed_{false};
  std::size_t error_chunk_ = 0;       // under mutex_
  std::exception_ptr error_;          // under mutex_
};

/// The sum of term(0) + ... + term(n - 1) in binary64, computed in blocks
/// of `block` terms on the pool and added in block order: the same bits for
/// any number of threads (not those of a plain left-to-right loop).
template <class Term>
double ordered_sum(ThreadPool& pool, std::size_t n, Term term, std::size_t block = 4096) {
  std::vector<double> part(ThreadPool::chunk_count(n, block), 0.0);
  pool.for_chunks(n, block, [&](std::size_t begin, std::size_t end) {
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += term(i);
    part[begin / block] = s;
  });
  double s = 0.0;
  for (const double x : part) s += x;
  return s;
}

}  // namespace vsdm
