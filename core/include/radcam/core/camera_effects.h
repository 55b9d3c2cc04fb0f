#pragma once

// What the camera does to the rendered radiance, in the order the renderer applies it. One struct
// for the scenario's `environment:` block and the renderer's options, so both take the same
// fields with the same defaults and checks.

#include "radcam/core/validator.h"

namespace radcam {

struct CameraEffects {
  double exposure_ev = 0.0;  // exposure compensation, EV (radiance times 2^ev), [-8, 8]
  double vignetting = 0.15;  // relative darkening at the image corners, [0, 1)
  double blur_px = 0.0;      // Gaussian blur standard deviation, pixels, [0, 20]; 0 = none
  double noise_sigma = 1.0;  // sensor noise standard deviation, 8-bit grey levels, [0, 50]

  // Keys at the level of the enclosing block (environment.noise_sigma, not a sub-block).
  template <class A>
  void Serialize(A* a) {
    a->Visit("exposure_ev", &exposure_ev);
    a->Visit("noise_sigma", &noise_sigma);
    a->Visit("blur_px", &blur_px);
    a->Visit("vignetting", &vignetting);
  }

  // Keys relative to the enclosing block, e.g. "render.noise_sigma must be in [0, 50] grey
  // levels, got -1".
  void Validate(const Validator& v) const;
};

}  // namespace radcam
