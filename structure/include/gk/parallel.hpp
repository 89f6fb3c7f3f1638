#pragma once
// Splits [0, n) into contiguous chunks run on the machine's cores (independent per-grain work).
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace gk {

template <class Body>  // body(begin, end)
void parallel_for(size_t n, Body body) {
  const size_t threads =
      std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), n / 4096 + 1));
  if (threads == 1) return body(size_t{0}, n);
  std::vector<std::thread> pool;
  const size_t chunk = (n + threads - 1) / threads;
  for (size_t t = 0; t < threads; ++t) {
    const size_t b = t * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back([=] { body(b, e); });
  }
  for (auto& th : pool) th.join();
}

}  // namespace gk
