#include "app/worker/driver_lock.h"

#include <atomic>

namespace rad::app {
namespace {
std::mutex driver_mutex;
std::atomic<bool> enabled{false};
}  // namespace

void DriverLock::configure_for(std::string_view renderer) {
  const bool software = renderer.find("llvmpipe") != std::string_view::npos ||
                        renderer.find("softpipe") != std::string_view::npos;
  enabled.store(software);
}

std::unique_lock<std::mutex> DriverLock::hold() {
  if (!enabled.load()) return {};
  return std::unique_lock<std::mutex>(driver_mutex);
}

}  // namespace rad::app
