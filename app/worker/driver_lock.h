#pragma once
// Mesa 22's llvmpipe crashes now and then when two threads draw at the same time, each in its
// own context (seen in the viewer: the worker's hemicubes against the window's frames, about one
// run in six; never with the calls serialised). So the viewer, and only the viewer, serialises
// its two threads' GL work with this lock: the window holds it for each frame, the worker for
// each batch of form-factor rows (DriverLockedRows below) and around each other piece of GL work
// (building and dropping the hemicube, the lights' passes). The library below knows nothing of
// it. It is switched on only for software rasterisers: with a GPU driver hold() locks nothing.

#include <cstddef>
#include <functional>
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

  // Called before each row with the rows computed since it was set (empty: none, and rows go
  // in the batches asked for). A long pass over every patch (the sky from rows) reports its
  // progress through it, and is cancelled by it throwing: between rows, nothing is half done.
  void set_between_batches(std::function<void(std::size_t rows_done)> hook) {
    between_batches_ = std::move(hook);
    rows_done_ = 0;
  }

 private:
  void do_compute_rows(std::span<const std::uint32_t> shooters, std::span<FormFactorRow> rows,
                       std::span<const double> importance) override {
    if (!between_batches_) {
      const auto lock = DriverLock::hold();
      inner_.compute_rows(shooters, rows, importance);
      return;
    }
    // One row at a time: a batch of hemicubes takes up to a few tenths of a second on
    // llvmpipe (they draw some 200,000 triangles at once), too long to wait for a cancel.
    for (std::size_t k = 0; k < shooters.size(); ++k) {
      between_batches_(rows_done_);
      const auto lock = DriverLock::hold();
      inner_.compute_rows(shooters.subspan(k, 1), rows.subspan(k, 1),
                          importance.empty() ? importance : importance.subspan(k, 1));
      ++rows_done_;
    }
  }
  FormFactorSource& inner_;
  FormFactorTraits traits_;
  std::function<void(std::size_t)> between_batches_;
  std::size_t rows_done_ = 0;
};

}  // namespace rad::app
