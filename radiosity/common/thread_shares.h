#pragma once
// Work split into shares that run at once: share 0 on the calling thread, shares 1 .. n - 1 on
// threads of their own. The callers deal their items out so that the answer does not depend on
// the number of shares.

#include <algorithm>
#include <thread>
#include <vector>

namespace rad {

// The threads an option asks for: `requested` where above 0, else one per hardware thread.
inline unsigned thread_count(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return std::max(1u, std::thread::hardware_concurrency());
}

// Calls share(k) for k in [0, shares) concurrently and returns when every call has; shares <= 1
// runs share(0) alone, on this thread.
template <typename Share>
void run_shares(unsigned shares, Share&& share) {
  if (shares <= 1) {
    share(0u);
    return;
  }
  std::vector<std::jthread> workers;
  workers.reserve(shares - 1);
  for (unsigned k = 1; k < shares; ++k) workers.emplace_back(share, k);
  share(0u);
}

}  // namespace rad
