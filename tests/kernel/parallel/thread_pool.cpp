// kernel/parallel/thread_pool.h: every index is visited once, the chunks do
// not depend on the thread count, the lowest chunk's exception comes back,
// the pool survives it, and ordered_sum gives the same bits on any number
// of threads (and differs from a plain loop only by rounding).
#include "kernel/parallel/thread_pool.h"

#include <atomic>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

TEST_CASE("for_chunks visits every index exactly once in fixed chunks", "[thread_pool]") {
  for (const unsigned threads : {1u, 2u, 3u, 8u}) {
    vsdm::ThreadPool pool(threads);
    CHECK(pool.size() == threads);
    for (const std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(7), std::size_t(1000), std::size_t(4097)})
      for (const std::size_t grain : {std::size_t(1), std::size_t(3), std::size_t(64), std::size_t(5000)}) {
        std::vector<std::atomic<int>> hits(n);
        std::vector<std::atomic<int>> chunk_seen(vsdm::ThreadPool::chunk_count(n, grain));
        pool.for_chunks(n, grain, [&](std::size_t b, std::size_t e) {
          REQUIRE(b % grain == 0);
          REQUIRE(e == std::min(n, b + grain));
          ++chunk_seen[b / grain];
          for (std::size_t i = b; i < e; ++i) ++hits[i];
        });
        for (std::size_t i = 0; i < n; ++i) REQUIRE(hits[i] == 1);
        for (auto& c : chunk_seen) REQUIRE(c == 1);
      }
  }
}

TEST_CASE("for_chunks rethrows the lowest chunk's exception and the pool goes on", "[thread_pool]") {
  for (const unsigned threads : {1u, 2u, 4u}) {
    vsdm::ThreadPool pool(threads);
    std::string what;
    try {
      pool.for_chunks(1000, 10, [&](std::size_t b, std::size_t) {
        if (b == 370 || b == 900) throw std::runtime_error("chunk " + std::to_string(b));
      });
    } catch (const std::runtime_error& e) {
      what = e.what();
    }
    // Chunk 900 may not have run at all (chunks after a failure are
    // skipped); when both ran, 370 is the one reported.
    CHECK(what == "chunk 370");
    std::atomic<std::size_t> sum{0};
    pool.for_chunks(100, 7, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) sum += i;
    });
    CHECK(sum == 4950);
  }
}

TEST_CASE("ordered_sum gives the same bits on any number of threads", "[thread_pool]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(100003);
  for (double& v : x) v = u(rng) * std::exp(20 * u(rng));  // magnitudes that make the order matter
  double plain = 0;
  for (const double v : x) plain += v;
  vsdm::ThreadPool one(1);
  const double ref = vsdm::ordered_sum(one, x.size(), [&](std::size_t i) { return x[i]; });
  for (const unsigned threads : {2u, 3u, 4u, 7u}) {
    vsdm::ThreadPool pool(threads);
    for (int rep = 0; rep < 3; ++rep) REQUIRE(vsdm::ordered_sum(pool, x.size(), [&](std::size_t i) { return x[i]; }) == ref);
  }
  double scale = 0;
  for (const double v : x) scale += std::fabs(v);
  CHECK(std::fabs(ref - plain) <= 1e-12 * scale);
  CHECK(vsdm::ordered_sum(one, 0, [&](std::size_t) { return 1.0; }) == 0.0);
}

TEST_CASE("resolve_threads: 0 means every available core", "[thread_pool]") {
  CHECK(vsdm::available_cores() >= 1);
  CHECK(vsdm::resolve_threads(0) == vsdm::available_cores());
  CHECK(vsdm::resolve_threads(3) == 3);
  vsdm::ThreadPool all(0);
  CHECK(all.size() == vsdm::available_cores());
}
