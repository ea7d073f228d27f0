#pragma once
// The bake's progress on stderr: shots, unshot fraction, hemicubes per second and an estimate
// of the time left. Redrawn in place on a terminal, a plain line now and then elsewhere.

#include <chrono>
#include <cstdint>

namespace rad::app {

class ProgressBar {
 public:
  explicit ProgressBar(double stop_unshot);
  // Cheap to call after every shot; draws at most a few times a second.
  void update(std::uint64_t shots, double unshot_fraction, std::uint64_t hemicubes, double seconds);
  // A phase before the shots (loading, meshing, the lights and the sky), shown in place on a
  // terminal until the next phase or the bar replaces it; nothing in a log, whose summary line
  // times every phase.
  void phase(const char* what);
  void finish();  // ends the line on a terminal

 private:
  double estimate_seconds_left(double unshot_fraction, double seconds) const;

  double stop_unshot_;
  bool terminal_;
  bool drawn_ = false;
  double next_draw_ = 0.0;
};

}  // namespace rad::app
