#pragma once
// Mesa 22's llvmpipe crashes now and then when two threads draw at the same time, each in its
// own context (seen in the viewer: the worker's hemicubes against the window's frames, about one
// run in six; never with the calls serialised). Code that may run GL on several threads takes
// this lock around its GL work. It is switched on only for software rasterisers: with a GPU
// driver hold() locks nothing.

#include <mutex>
#include <string_view>

namespace rad::app {

class DriverLock {
 public:
  // Switches the lock on if `renderer` (GL_RENDERER) names a driver that needs it.
  static void configure_for(std::string_view renderer);
  // Held until the returned lock goes out of scope; empty when the lock is off.
  static std::unique_lock<std::mutex> hold();
};

}  // namespace rad::app
