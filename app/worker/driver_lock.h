#pragma once
// Mesa 22's llvmpipe crashes now and then when two threads draw at the same time, each in its
// own context (seen in the viewer: the worker's hemicubes against the window's frames, about one
// run in six; never with the calls serialised). So the viewer, and only the viewer, serialises
// its two threads' GL work with this lock: the window holds it for each frame, the worker around
// each piece of its GL work (each batch of hemicubes' draws and read-back, but not their culling:
// HemicubeOptions::gl_section; making and dropping the hemicube and the sky's buffers, but not
// the CPU work of their set-up; each of the sky's passes, but not their sampling), letting a
// waiting frame in between its draws and while it waits for the rasteriser (yield()). The library
// below knows nothing of it. It is switched on only for software rasterisers: with a GPU driver
// hold() locks nothing.

#include <cstddef>
#include <functional>
#include <mutex>
#include <span>
#include <string_view>
#include <utility>

#include "radiosity/form_factors/form_factors.h"

namespace rad::app {

class DriverLock {
 public:
  // Switches the lock on if `renderer` (GL_RENDERER) names a driver that needs it.
  static void configure_for(std::string_view renderer);

  // The lock held, until it goes out of scope; holds nothing when the lock is off.
  class Held {
   public:
    Held() = default;
    Held(Held&& other) noexcept : holding_(std::exchange(other.holding_, false)) {}
    Held& operator=(Held&&) = delete;
    Held(const Held&) = delete;
    ~Held();

   private:
    friend class DriverLock;
    explicit Held(bool holding) : holding_(holding) {}
    bool holding_ = false;
  };
  // Waits for the lock in turn: whoever asked first gets it first. A plain mutex would let the
  // worker, which lets go and asks again at once between its batches, take it back before the
  // window's waiting frame wakes, and a frame could wait for several batches.
  static Held hold();
  // For the holder alone: lets whoever waits have the lock first, then takes it back in turn;
  // nothing where no one waits or the lock is off. Between the draws of a long piece of GL work
  // (a hemicube's faces, a sky pass's parts), so that a frame of the window's waits for one
  // draw, not for all.
  static void yield();
};

// The worker's form factors as the solver and the sky ask for them: as given, or, while a hook
// is set, one row at a time with the hook called before each.
class HookedRows final : public FormFactorSource {
 public:
  explicit HookedRows(FormFactorSource& inner) : inner_(inner), traits_(inner.traits()) {}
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
      inner_.compute_rows(shooters, rows, importance);
      return;
    }
    // One row at a time: a batch of hemicubes takes up to a few tenths of a second on
    // llvmpipe (they draw some 200,000 triangles at once), too long to wait for a cancel.
    for (std::size_t k = 0; k < shooters.size(); ++k) {
      between_batches_(rows_done_);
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
