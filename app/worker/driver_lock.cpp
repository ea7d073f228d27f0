#include "app/worker/driver_lock.h"

#include <atomic>
#include <condition_variable>
#include <cstdint>

namespace rad::app {
namespace {

// A ticket lock: each hold() takes the next ticket and waits until it is served.
struct Turns {
  std::mutex mutex;
  std::condition_variable served;
  std::uint64_t next = 0;     // the ticket the next hold() takes
  std::uint64_t serving = 0;  // the ticket that holds the lock
};

Turns& turns() {
  static Turns instance;
  return instance;
}

std::atomic<bool> enabled{false};

}  // namespace

void DriverLock::configure_for(std::string_view renderer) {
  const bool software = renderer.find("llvmpipe") != std::string_view::npos ||
                        renderer.find("softpipe") != std::string_view::npos;
  enabled.store(software);
}

DriverLock::Held DriverLock::hold() {
  if (!enabled.load()) return Held();
  Turns& t = turns();
  std::unique_lock<std::mutex> lock(t.mutex);
  const std::uint64_t ticket = t.next++;
  t.served.wait(lock, [&] { return t.serving == ticket; });
  return Held(true);
}

void DriverLock::yield() {
  if (!enabled.load()) return;
  Turns& t = turns();
  std::unique_lock<std::mutex> lock(t.mutex);
  if (t.next == t.serving + 1) return;  // no one waits
  ++t.serving;
  const std::uint64_t ticket = t.next++;
  t.served.notify_all();
  t.served.wait(lock, [&] { return t.serving == ticket; });
}

DriverLock::Held::~Held() {
  if (!holding_) return;
  Turns& t = turns();
  {
    const std::lock_guard<std::mutex> lock(t.mutex);
    ++t.serving;
  }
  t.served.notify_all();
}

}  // namespace rad::app
