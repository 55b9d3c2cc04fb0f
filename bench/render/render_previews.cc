// Writes the preview images of docs/images/ (docs/renderer.md): the default-like station at
// 960x600 and 240x150, and a dusk variant, all without sensor noise, the 240x150 one
// supersampled 2x2.
//   radcam_render_previews [OUTPUT_DIR [--ids]]
// --ids also writes a false-colour instance buffer next to each image.

#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "default_scene.h"
#include "radcam/core/error.h"
#include "radcam/render/renderer.h"

namespace {

cv::Mat FalseColour(const cv::Mat& ids) {
  cv::Mat out(ids.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      const std::uint32_t id = static_cast<std::uint32_t>(ids.at<int>(v, u));
      if (id == 0) continue;
      const std::uint32_t h = id * 2654435761u;
      out.at<cv::Vec3b>(v, u) =
          cv::Vec3b(64 + (h & 0xbf), 64 + ((h >> 8) & 0xbf), 64 + ((h >> 16) & 0xbf));
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "docs/images";
  const bool ids = argc > 2 && std::string(argv[2]) == "--ids";
  try {
    using namespace radcam;
    using namespace radcam::render;
    const DefaultStation st = MakeDefaultStation(1);
    const RoadGeometry road(st.road_spec);
    struct Shot {
      std::string name;
      int width, height;
      Preset preset;
    };
    const std::vector<Shot> shots = {{"station_day_960x600", 960, 600, Preset::kDay},
                                     {"station_day_240x150", 240, 150, Preset::kDay},
                                     {"station_dusk_960x600", 960, 600, Preset::kDusk}};
    for (const Shot& shot : shots) {
      // Without sensor noise (it would make the PNG files several times larger); the small one
      // 2x2 supersampled (as a 1920x1200 render resized would be smooth).
      RenderOptions o = WithPreset(st.options, shot.preset);
      o.effects.noise_sigma = 0.0;
      o.supersampling = shot.width < 480 ? 2 : 1;
      Renderer renderer(road, o);
      const RenderResult r = renderer.Render(st.world, st.camera.Rescaled(shot.width, shot.height),
                                             st.T_camera_world, 1);
      const std::string path = dir + "/" + shot.name + ".png";
      if (!cv::imwrite(path, r.bgr, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
        throw Error("cannot write " + path);
      }
      int visible = 0;
      for (const auto& v : r.visibility) visible += v.visible_pixels > 0;
      std::printf("%s: %zu vehicles, %d visible\n", path.c_str(), st.world.vehicles.size(),
                  visible);
      if (ids) cv::imwrite(dir + "/" + shot.name + "_ids.png", FalseColour(r.instance_ids));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radcam_render_previews: %s\n", e.what());
    return 1;
  }
  return 0;
}
