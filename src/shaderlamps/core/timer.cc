#include "shaderlamps/core/timer.h"

#include "shaderlamps/core/logging.h"

namespace shaderlamps {

ScopedTimer::ScopedTimer(std::string label, double* accumulate_s)
    : label_(std::move(label)), accumulate_s_(accumulate_s) {}

ScopedTimer::~ScopedTimer() {
  const double seconds = timer_.ElapsedSeconds();
  if (accumulate_s_ != nullptr) *accumulate_s_ += seconds;
  LogDebug("{}: {:.3f} ms", label_, seconds * 1e3);
}

}  // namespace shaderlamps
