#pragma once
// Mesa 22's llvmpipe crashes now and then when two threads draw at the same time, each in its
// own context (seen in the viewer: the worker's hemicubes against the window's frames, about one
// run in six; never with the calls serialised). So the viewer, and only the viewer, serialises
// its two threads' GL work with this lock: the window holds it for each frame, the worker for
// each batch of form-factor rows (DriverLockedRows below) and around each other piece of GL work
// (building and dropping the hemicube, the lights' passes). The library below knows nothing of
// it. It is switched on only for software rasterisers: with a GPU driver hold() locks nothing.

#include <mutex>
#include <span>
#include <string_view>

#include "radiosity/form_factors/form_factors.h"

namespace rad::app {

class DriverLock {
 public:
  // Switches the lock on if `renderer` (GL_RENDERER) names a driver that needs it.
  static void configure_for(std::string_view renderer);
  // Held until the returned lock goes out of scope; empty when the lock is off.
  static std::unique_lock<std::mutex> hold();
};

// The worker's form factors: each batch of rows computed under the driver lock, so that a frame
// of the window's waits at most for one batch of hemicubes, not for a whole solve or sky.
class DriverLockedRows final : public FormFactorSource {
 public:
  explicit DriverLockedRows(FormFactorSource& inner) : inner_(inner), traits_(inner.traits()) {}
  FormFactorTraits traits() const override { return traits_; }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override {
    const auto lock = DriverLock::hold();
    inner_.compute_rows(shooters, rows, importance);
  }
  FormFactorSource& inner_;
  FormFactorTraits traits_;
};

}  // namespace rad::app
