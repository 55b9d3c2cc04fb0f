#include <string>
#include <vector>

#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/eval/evaluate.h"

namespace radcam::eval {

using S = EvalStage;

namespace {

struct Axes {
  double tilt = -1, pan = -1, roll = -1, total = -1;  // -1: not checked
  template <class A>
  void Serialize(A* a) {
    a->Visit("tilt", &tilt);
    a->Visit("pan", &pan);
    a->Visit("roll", &roll);
    a->Visit("total", &total);
  }
};
struct Thresholds {
  Axes initial, coarse, fine, refined;
  template <class A>
  void Serialize(A* a) {
    a->Visit("initial", &initial);
    a->Visit("coarse", &coarse);
    a->Visit("fine", &fine);
    a->Visit("refined", &refined);
  }
};

}  // namespace

std::vector<std::string> CheckThresholds(const Report& rep, const std::string& path) {
  Thresholds t;
  ConfigDocument::FromFile(path).Read(&t);
  std::vector<std::string> worse;
  for (const auto& [stage, axes] :
       {std::pair{S::kInitial, t.initial}, std::pair{S::kCoarse, t.coarse},
        std::pair{S::kFine, t.fine}, std::pair{S::kRefined, t.refined}}) {
    if (rep.stages[stage].count == 0) continue;
    const RotationError& m = rep.stages[stage].mean;
    for (const auto& [axis, limit, value] :
         {std::tuple{"tilt", axes.tilt, m.tilt_deg}, std::tuple{"pan", axes.pan, m.pan_deg},
          std::tuple{"roll", axes.roll, m.roll_deg},
          std::tuple{"total", axes.total, m.total_deg}}) {
      if (limit >= 0 && value > limit) {
        char line[128];
        std::snprintf(line, sizeof(line), "%s.%s %.3f > %.3f deg",
                      std::string(EnumName(stage)).c_str(), axis, value, limit);
        worse.push_back(line);
      }
    }
  }
  return worse;
}

}  // namespace radcam::eval
