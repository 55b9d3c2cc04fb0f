#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "plots.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/eval/evaluate.h"

namespace radcam::eval {

namespace fs = std::filesystem;
using S = EvalStage;

namespace {

nlohmann::json Json(const RotationError& e) {
  return {{"tilt", e.tilt_deg}, {"pan", e.pan_deg}, {"roll", e.roll_deg}, {"total", e.total_deg}};
}

nlohmann::json Json(const TiltPanRoll& e) {
  return {{"tilt", e.tilt_deg}, {"pan", e.pan_deg}, {"roll", e.roll_deg}};
}

// For a cascade of several fine stages, which of them the "fine" row is after.
std::string FineStagesNote(int fine_stages) {
  if (fine_stages < 2) return "";
  std::string names = "fine";
  for (int k = 2; k <= fine_stages; ++k)
    names += (k == fine_stages ? " and fine" : ", fine") + std::to_string(k);
  return "; the fine row is after the cascade's " + std::to_string(fine_stages) + " fine stages (" +
         names + ")";
}

nlohmann::json ReportJson(const Report& rep) {
  nlohmann::json j;
  j["protocol"] = std::string(EnumName(rep.protocol));
  j["dataset"] = rep.dataset;
  j["model"] = rep.model;
  j["fine_stages"] = rep.fine_stages;
  j["frames"] = rep.frames;
  j["samples"] = rep.samples;
  j["untrusted_samples"] = rep.untrusted_samples;
  j["trust_margin_deg"] = rep.trust_margin_deg;
  j["restart_pairs"] = rep.restart_pairs;
  if (rep.refined_by_motion || rep.refined_by_verticals) {
    const refine::MotionPanSummary& m = rep.motion_left_out;
    j["refine"] = {{"method", rep.refined_by_verticals
                                  ? (rep.refined_by_motion ? "roll-from-verticals+pan-from-motion"
                                                           : "roll-from-verticals")
                                  : "pan-from-motion"},
                   {"kept", rep.refinements_kept},
                   {"rolled_by_verticals", rep.rolled_by_verticals}};
    if (rep.refined_by_motion) {
      j["refine"]["pairs_left_out"] = {{"gap", m.left_out_gap},
                                       {"radar", m.left_out_radar},
                                       {"matches", m.left_out_matches},
                                       {"turning", m.left_out_turning}};
    }
  } else if (rep.refined) {
    const refine::RefineOptions& r = rep.refine_options;
    j["refine"] = {{"method", "lower-edges"},
                   {"background_frames", r.background_frames},
                   {"foreground_threshold", r.foreground_threshold},
                   {"close_px", r.close_px},
                   {"road_offset_m", r.road_offset_m},
                   {"truncation_px", r.truncation_px},
                   {"wide_steps", r.wide_steps},
                   {"wide_truncation_factor", r.wide_truncation_factor},
                   {"first_step_deg", r.first_step_deg},
                   {"last_step_deg", r.last_step_deg},
                   {"roll_starts", r.roll_starts},
                   {"roll_start_spacing_deg", r.roll_start_spacing_deg},
                   {"polish_truncation_px", r.polish_truncation_px},
                   {"polish_first_step_deg", r.polish_first_step_deg},
                   {"diagonal_moves", r.diagonal_moves},
                   {"from", rep.refined_from_initial ? "initial" : "fine"},
                   {"accept_ratio", rep.refine_accept_ratio},
                   {"kept", rep.refinements_kept},
                   {"estimate_road_offset", r.estimate_road_offset},
                   {"road_offsets_m", rep.refine_road_offsets_m}};
  }
  for (EvalStage stage : kEvalStages) {
    const Summary& s = rep.stages[stage];
    if (s.count == 0) continue;
    const std::string name(EnumName(stage));
    j["stages"][name] = Json(s.mean);
    j["medians"][name] = Json(s.median);
    j["p95"][name] = Json(s.p95);
    j["counts"][name] = s.count;
    j["bias"][name] = Json(rep.bias[stage]);
    j["residual_slope"][name] = Json(rep.residual_slope[stage]);
  }
  for (const auto& [w, s] : rep.temporal)
    j["temporal"].push_back({{"window", w}, {"fine", Json(s.mean)}});
  for (const StationErrors& st : rep.stations) {
    j["stations"].push_back({{"rig", st.rig},
                             {"samples", st.samples},
                             {"initial_total", st.initial_total_deg},
                             {"fine", Json(st.mean)},
                             {"fine_bias", Json(st.bias)}});
  }
  for (const BiasCorrelation& c : rep.bias_correlations)
    j["bias_correlations"].push_back(
        {{"path", c.path}, {"r", Json(c.r)}, {"slope", Json(c.slope)}});
  for (const DetectionBin& b : rep.by_detections) {
    j["by_detections"]["bins"].push_back({{"min_detections", b.min_detections},
                                          {"max_detections", b.max_detections},
                                          {"samples", b.samples},
                                          {"fine", Json(b.mean)},
                                          {"fine_bias", Json(b.bias)}});
  }
  if (!rep.by_detections.empty()) {
    j["by_detections"]["slope"] = Json(rep.detections_slope);
    j["by_detections"]["r"] = Json(rep.detections_r);
  }
  return j;
}

// What the stage "refined" of a report is, as a clause of its opening sentence ("" if none).
std::string RefinedNote(const Report& rep) {
  return !rep.refined ? ""
         : rep.refined_by_verticals
             ? "; \"refined\" is the fine estimate turned in roll until the radar's world up "
               "lands on its image's verticals (radcam eval --roll-from-verticals), on " +
                   std::to_string(rep.rolled_by_verticals) + " of " + std::to_string(rep.samples) +
                   " samples" +
                   (rep.refined_by_motion
                        ? ", then by the pan its frame's motion asks for (--pan-from-motion) on " +
                              std::to_string(rep.refinements_kept)
                        : std::string())
         : rep.refined_by_motion
             ? "; \"refined\" is the fine estimate turned by the pan its frame's motion asks for "
               "(the camera's direction of travel to the next frame against the radar's "
               "velocity from its range rates; radcam eval --pan-from-motion), on " +
                   std::to_string(rep.refinements_kept) + " of " + std::to_string(rep.samples) +
                   " samples (the rest: no usable pair of frames, the fine estimate)"
         : rep.refined_from_initial ? "; \"refined\" is the refinement alone, from each sample's "
                                      "decalibrated extrinsic, against the lower edges of the "
                                      "moving vehicles in its frame (radcam eval --refine "
                                      "--refine-from initial)"
                                    : "; \"refined\" is the fine estimate refined in its frame "
                                      "against the lower edges of the moving vehicles (radcam "
                                      "eval --refine)";
}

std::string ReportMarkdown(const Report& rep) {
  std::ostringstream md;
  char line[256];
  md << "# radcam evaluation: " << EnumName(rep.protocol) << " protocol\n\n";
  md << "Dataset `" << rep.dataset << "`, model `" << rep.model << "`: " << rep.frames
     << " frames, " << rep.samples << " samples"
     << (rep.protocol == Protocol::kRandom ? ""
                                           : ", errors per decalibration = mean over its samples")
     << FineStagesNote(rep.fine_stages)
     << (rep.restart_pairs > 0
             ? "; each sample's estimate is the average of the cascade from its initial "
               "extrinsic and from " +
                   std::to_string(rep.restart_pairs) +
                   " opposite pairs of restarts around the first estimate"
             : "")
     << RefinedNote(rep)
     << (rep.refined && rep.refine_accept_ratio > 0 && !rep.sample_refine_rms_px.empty()
             ? ", kept where it lowered the RMS distance to the edges below " +
                   FormatNumber(rep.refine_accept_ratio) + "x its start (" +
                   std::to_string(rep.refinements_kept) + " of " +
                   std::to_string(rep.sample_refine_rms_px.size()) + " samples)"
             : "")
     << ".\n\nMean absolute error, degrees:\n\n| stage | tilt | pan | roll | total "
        "|\n|---|---|---|---|---|\n";
  for (EvalStage stage : kEvalStages) {
    if (rep.stages[stage].count == 0) continue;
    const RotationError& m = rep.stages[stage].mean;
    std::snprintf(line, sizeof(line), "| %s | %.2f | %.2f | %.2f | %.2f |\n",
                  std::string(EnumName(stage)).c_str(), m.tilt_deg, m.pan_deg, m.roll_deg,
                  m.total_deg);
    md << line;
  }
  std::snprintf(line, sizeof(line),
                "\n%ld of %ld samples (%.1f %%) got a correction outside the model's trained "
                "decalibration range (+ %.1f deg): `radcam calibrate` would not trust them.\n",
                rep.untrusted_samples, rep.samples,
                100.0 * rep.untrusted_samples / std::max(1L, rep.samples), rep.trust_margin_deg);
  md << line;
  md << "\nThe paper (test set T1, random protocol): initial 4.45 / 4.95 / 2.52 / 7.90, coarse "
        "0.46 / 0.81 / "
        "2.43 / 2.78, fine 0.21 / 0.32 / 1.32 / 1.45; static protocol, fine: 0.21 / 0.35 / "
        "1.33.\n\n";
  md << "Median and 95th percentile:\n\n| stage | median tilt / pan / roll / total | p95 tilt / "
        "pan / roll / total |\n|---|---|---|\n";
  for (EvalStage stage : kEvalStages) {
    const Summary& s = rep.stages[stage];
    if (s.count == 0) continue;
    std::snprintf(line, sizeof(line),
                  "| %s | %.2f / %.2f / %.2f / %.2f | %.2f / %.2f / %.2f / %.2f |\n",
                  std::string(EnumName(stage)).c_str(), s.median.tilt_deg, s.median.pan_deg,
                  s.median.roll_deg, s.median.total_deg, s.p95.tilt_deg, s.p95.pan_deg,
                  s.p95.roll_deg, s.p95.total_deg);
    md << line;
  }
  md << "\nMean signed error (bias, degrees) and the share of the initial error each stage "
        "leaves (the slope of its signed error on the initial one; 0: all corrected):\n\n"
        "| stage | bias tilt / pan / roll | left tilt / pan / roll |\n|---|---|---|\n";
  for (EvalStage stage : {S::kCoarse, S::kFine, S::kRefined}) {
    if (rep.stages[stage].count == 0) continue;
    const TiltPanRoll &b = rep.bias[stage], &k = rep.residual_slope[stage];
    std::snprintf(line, sizeof(line), "| %s | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f |\n",
                  std::string(EnumName(stage)).c_str(), b.tilt_deg, b.pan_deg, b.roll_deg,
                  k.tilt_deg, k.pan_deg, k.roll_deg);
    md << line;
  }
  if (!rep.temporal.empty()) {
    md << "\nTemporal averaging (fine corrections of consecutive frames averaged), mean error:\n\n"
          "| window | tilt | pan | roll | total |\n|---|---|---|---|---|\n";
    for (const auto& [w, s] : rep.temporal) {
      std::snprintf(line, sizeof(line), "| %d | %.2f | %.2f | %.2f | %.2f |\n", w, s.mean.tilt_deg,
                    s.mean.pan_deg, s.mean.roll_deg, s.mean.total_deg);
      md << line;
    }
  }
  if (!rep.stations.empty()) {
    md << "\nPer station (rig), fine stage (all of them in `stations.csv`, with their drawn "
          "scenario values):\n\n| rig | samples | initial total | bias tilt / pan / roll | mean "
          "tilt / pan / roll / total |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rep.stations.size() && k < 30; ++k) {
      const StationErrors& st = rep.stations[k];
      std::snprintf(line, sizeof(line),
                    "| %d | %ld | %.2f | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f / %.2f |\n",
                    st.rig, st.samples, st.initial_total_deg, st.bias.tilt_deg, st.bias.pan_deg,
                    st.bias.roll_deg, st.mean.tilt_deg, st.mean.pan_deg, st.mean.roll_deg,
                    st.mean.total_deg);
      md << line;
    }
    if (rep.stations.size() > 30) md << "| ... | | | | |\n";
  }
  if (!rep.bias_correlations.empty()) {
    md << "\nWhat the stations' fine bias follows, over " << rep.stations.size()
       << " stations (Pearson's r; slope in degrees of bias per unit of the value):\n\n"
          "| drawn value | tilt r | tilt slope | pan r | pan slope | roll r |\n"
          "|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < rep.bias_correlations.size() && k < 8; ++k) {
      const BiasCorrelation& c = rep.bias_correlations[k];
      std::snprintf(line, sizeof(line), "| %s | %+.2f | %+.3f | %+.2f | %+.3f | %+.2f |\n",
                    c.path.c_str(), c.r.tilt_deg, c.slope.tilt_deg, c.r.pan_deg, c.slope.pan_deg,
                    c.r.roll_deg);
      md << line;
    }
  }
  if (!rep.by_detections.empty()) {
    const TiltPanRoll &k = rep.detections_slope, &r = rep.detections_r;
    std::snprintf(line, sizeof(line),
                  "\nFine stage against the detections in the image (each fifth of the samples; "
                  "the signed error's slope per detection: tilt %+.3f (r %+.2f), pan %+.3f "
                  "(r %+.2f), roll %+.3f (r %+.2f) deg):\n\n",
                  k.tilt_deg, r.tilt_deg, k.pan_deg, r.pan_deg, k.roll_deg, r.roll_deg);
    md << line
       << "| detections | samples | bias tilt / pan / roll | mean tilt / pan / roll / "
          "total |\n|---|---|---|---|\n";
    for (const DetectionBin& b : rep.by_detections) {
      std::snprintf(line, sizeof(line),
                    "| %d-%d | %ld | %+.2f / %+.2f / %+.2f | %.2f / %.2f / %.2f / %.2f |\n",
                    b.min_detections, b.max_detections, b.samples, b.bias.tilt_deg, b.bias.pan_deg,
                    b.bias.roll_deg, b.mean.tilt_deg, b.mean.pan_deg, b.mean.roll_deg,
                    b.mean.total_deg);
      md << line;
    }
  }
  if (rep.protocol == Protocol::kRandom) md << "\n![Error histograms](histograms.png)\n";
  if (rep.protocol != Protocol::kRandom) md << "\n![Errors per decalibration](static.png)\n";
  if (!rep.temporal.empty()) md << "\n![Error against window length](temporal.png)\n";
  for (std::size_t i = 0; i < rep.overlays.size(); ++i) {
    md << "\n![Sample " << i << ": initial, coarse, fine](overlay-" << i << ".png)\n";
  }
  return md.str();
}

// The tables for plotting: per_decalibration.csv (static, temporal) or samples.csv (random), and
// stations.csv for a test set of several stations.
void WriteTables(const Report& rep, const fs::path& dir) {
  if (rep.protocol != Protocol::kRandom) {
    // One row per decalibration: its errors, then the decalibration applied and the fine
    // stage's mean signed error, so a plot can show what is left of each angle.
    std::string csv =
        "decalibration,initial_total_deg,coarse_total_deg,fine_total_deg,fine_tilt_deg,fine_pan_"
        "deg,fine_roll_deg,samples,applied_tilt_deg,applied_pan_deg,applied_roll_deg,fine_tilt_"
        "signed_deg,fine_pan_signed_deg,fine_roll_signed_deg\n";
    const auto& fine = rep.errors[S::kFine];
    for (std::size_t k = 0; k < fine.size(); ++k) {
      const TiltPanRoll& a = rep.decalibrations[k];
      const TiltPanRoll& s = rep.signed_errors[S::kFine][k];
      char line[320];
      std::snprintf(line, sizeof(line),
                    "%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%ld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", k,
                    rep.errors[S::kInitial][k].total_deg, rep.errors[S::kCoarse][k].total_deg,
                    fine[k].total_deg, fine[k].tilt_deg, fine[k].pan_deg, fine[k].roll_deg,
                    rep.decalibration_samples[k], a.tilt_deg, a.pan_deg, a.roll_deg, s.tilt_deg,
                    s.pan_deg, s.roll_deg);
      csv += line;
    }
    WriteFileAtomically((dir / "per_decalibration.csv").string(), csv);
  } else {
    // Every sample's signed error per stage, for analyses the report does not make.
    std::string csv =
        "frame,rig,detections,initial_tilt_deg,initial_pan_deg,initial_roll_deg,coarse_tilt_deg,"
        "coarse_pan_deg,coarse_roll_deg,fine_tilt_deg,fine_pan_deg,fine_roll_deg,"
        "fine_total_deg,trusted";
    csv += rep.refined ? ",refined_tilt_deg,refined_pan_deg,refined_roll_deg,refined_rms_px,"
                         "refine_initial_rms_px\n"
                       : "\n";
    for (std::size_t i = 0; i < rep.sample_frames.size(); ++i) {
      csv += rep.sample_frames[i] + "," + std::to_string(rep.sample_rigs[i]) + "," +
             std::to_string(rep.sample_detections[i]);
      char line[256];
      for (EvalStage stage : {S::kInitial, S::kCoarse, S::kFine}) {
        const TiltPanRoll& e = rep.signed_errors[stage][i];
        std::snprintf(line, sizeof(line), ",%.4f,%.4f,%.4f", e.tilt_deg, e.pan_deg, e.roll_deg);
        csv += line;
      }
      std::snprintf(line, sizeof(line), ",%.4f,%d", rep.errors[S::kFine][i].total_deg,
                    rep.sample_trusted[i] ? 1 : 0);
      csv += line;
      if (rep.refined) {
        const TiltPanRoll& e = rep.signed_errors[S::kRefined][i];
        std::snprintf(line, sizeof(line), ",%.4f,%.4f,%.4f,%.3f,%.3f", e.tilt_deg, e.pan_deg,
                      e.roll_deg, rep.sample_refine_rms_px[i], rep.sample_refine_initial_rms_px[i]);
        csv += line;
      }
      csv += "\n";
    }
    WriteFileAtomically((dir / "samples.csv").string(), csv);
  }
  if (!rep.stations.empty()) {
    // The drawn values as columns, in the first station's order (every synthetic station of one
    // scenario draws the same ones).
    std::vector<std::string> paths;
    for (const DrawnValue& v : rep.stations.front().drawn) paths.push_back(v.path);
    std::string csv =
        "rig,samples,initial_total_deg,fine_tilt_deg,fine_pan_deg,fine_roll_deg,"
        "fine_total_deg,fine_tilt_bias_deg,fine_pan_bias_deg,fine_roll_bias_deg";
    for (const std::string& p : paths) csv += "," + p;
    csv += "\n";
    for (const StationErrors& st : rep.stations) {
      char line[320];
      std::snprintf(line, sizeof(line), "%d,%ld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", st.rig,
                    st.samples, st.initial_total_deg, st.mean.tilt_deg, st.mean.pan_deg,
                    st.mean.roll_deg, st.mean.total_deg, st.bias.tilt_deg, st.bias.pan_deg,
                    st.bias.roll_deg);
      csv += line;
      for (const std::string& p : paths) {
        std::string value;
        for (const DrawnValue& v : st.drawn)
          if (v.path == p) value = v.value;
        // radcam's CSV has no quoting: a drawn text value never holds a comma, but be sure.
        std::replace(value.begin(), value.end(), ',', ';');
        csv += "," + value;
      }
      csv += "\n";
    }
    WriteFileAtomically((dir / "stations.csv").string(), csv);
  }
}

}  // namespace

void WriteReport(const Report& rep, const std::string& folder) {
  const fs::path dir(folder);
  fs::create_directories(dir);
  WriteFileAtomically((dir / "report.json").string(), ReportJson(rep).dump(2) + "\n");
  WriteFileAtomically((dir / "report.md").string(), ReportMarkdown(rep));
  if (rep.protocol == Protocol::kRandom) Histograms(rep, dir / "histograms.png");
  for (std::size_t i = 0; i < rep.overlays.size(); ++i) {
    WritePng(rep.overlays[i], dir / ("overlay-" + std::to_string(i) + ".png"));
  }
  if (rep.protocol != Protocol::kRandom) StaticDistribution(rep, dir / "static.png");
  if (!rep.temporal.empty()) TemporalCurve(rep, dir / "temporal.png");
  WriteTables(rep, dir);
}

}  // namespace radcam::eval
