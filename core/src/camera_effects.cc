#include "radcam/core/camera_effects.h"

#include <cmath>

#include "radcam/core/format.h"

namespace radcam {

void CameraEffects::Validate(const Validator& v) const {
  auto in_range = [](double x, double lo, double hi) {
    return std::isfinite(x) && x >= lo && x <= hi;
  };
  if (!in_range(exposure_ev, -8, 8)) {
    return v.Fail("exposure_ev", " must be in [-8, 8] EV, got " + FormatNumber(exposure_ev));
  }
  if (!std::isfinite(vignetting) || vignetting < 0 || vignetting >= 1) {
    return v.Fail("vignetting", " must be in [0, 1), got " + FormatNumber(vignetting));
  }
  if (!in_range(blur_px, 0, 20)) {
    return v.Fail("blur_px", " must be in [0, 20] pixels, got " + FormatNumber(blur_px));
  }
  if (!in_range(noise_sigma, 0, 50)) {
    return v.Fail("noise_sigma",
                  " must be in [0, 50] grey levels, got " + FormatNumber(noise_sigma));
  }
}

}  // namespace radcam
