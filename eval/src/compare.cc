#include "radcam/eval/compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "radcam/core/error.h"
#include "radcam/core/format.h"

namespace radcam::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Axes {
  double tilt = 0, pan = 0, roll = 0, total = 0;
};

struct Digest {
  std::string protocol, dataset, model;
  long samples = 0;
  Axes initial, coarse, fine;
  std::optional<Axes> refined;  // radcam eval --refine
  long flagged = -1;  // samples the trust check flags; -1: a report from before it counted them
  std::vector<std::pair<int, double>> temporal;  // window -> fine total, degrees
};

const json& Field(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": no field '" + key + "'");
  return j.at(key);
}

double Number(const json& j, const std::string& key, const std::string& where) {
  const json& v = Field(j, key, where);
  if (!v.is_number()) throw Error(where + "." + key + ": expected a number, got " + v.dump());
  return v.get<double>();
}

Axes ReadAxes(const json& j, const std::string& where) {
  return {Number(j, "tilt", where), Number(j, "pan", where), Number(j, "roll", where),
          Number(j, "total", where)};
}

Digest Read(const fs::path& folder) {
  const fs::path file = folder / "report.json";
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot read (is this an eval report folder?)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  const std::string w = file.string();
  Digest d;
  d.protocol = Field(j, "protocol", w).get<std::string>();
  d.dataset = Field(j, "dataset", w).get<std::string>();
  d.model = Field(j, "model", w).get<std::string>();
  d.samples = static_cast<long>(Number(j, "samples", w));
  const json& stages = Field(j, "stages", w);
  d.initial = ReadAxes(Field(stages, "initial", w + ": stages"), w + ": stages.initial");
  d.coarse = ReadAxes(Field(stages, "coarse", w + ": stages"), w + ": stages.coarse");
  d.fine = ReadAxes(Field(stages, "fine", w + ": stages"), w + ": stages.fine");
  if (stages.contains("refined"))
    d.refined = ReadAxes(stages.at("refined"), w + ": stages.refined");
  if (j.contains("untrusted_samples"))
    d.flagged = static_cast<long>(Number(j, "untrusted_samples", w));
  if (j.contains("temporal")) {
    for (const json& t : j.at("temporal")) {
      d.temporal.emplace_back(
          static_cast<int>(Number(t, "window", w + ": temporal[]")),
          Number(Field(t, "fine", w + ": temporal[]"), "total", w + ": temporal[].fine"));
    }
  }
  return d;
}

std::string F(double v) { return FormatFixed(v, 2); }

std::string Triple(const Axes& a) {
  return F(a.tilt) + " / " + F(a.pan) + " / " + F(a.roll) + " / **" + F(a.total) + "**";
}

}  // namespace

std::string CompareReports(const std::vector<ReportRow>& rows, const CompareOptions& o) {
  if (rows.empty()) throw Error("no reports to compare");
  std::vector<Digest> digests;
  for (const ReportRow& r : rows) digests.push_back(Read(r.folder));
  const fs::path base = fs::absolute(o.relative_to);
  auto link = [&](const std::string& folder, const std::string& file) {
    return fs::relative(fs::absolute(fs::path(folder) / file), base).generic_string();
  };
  std::ostringstream md;
  md << "# " << o.title << "\n\n"
     << "Mean absolute error per sample (random protocol) or per decalibration (static, "
        "temporal), degrees, as tilt / pan / roll / **total**. \"fine / initial\" is the fine "
        "stage's total error as a share of the initial one; \"flagged\" the samples whose "
        "correction the trust check flags (outside the model's trained range + its margin: "
        "figures not to believe).\n\n"
     << "| report | protocol | samples | initial | coarse | fine | fine / initial | flagged |";
  const bool refined = std::any_of(digests.begin(), digests.end(),
                                   [](const Digest& d) { return d.refined.has_value(); });
  md << (refined ? " refined |\n|---|---|---|---|---|---|---|---|---|\n"
                 : "\n|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Digest& d = digests[i];
    const double share = d.initial.total > 0 ? d.fine.total / d.initial.total : 0;
    md << "| [" << rows[i].label << "](" << link(rows[i].folder, "report.md") << ") | "
       << d.protocol << " | " << d.samples << " | " << Triple(d.initial) << " | "
       << Triple(d.coarse) << " | " << Triple(d.fine) << " | " << FormatFixed(100 * share, 0)
       << " % | " << (d.flagged < 0 ? std::string("—") : std::to_string(d.flagged)) << " |";
    if (refined) md << " " << (d.refined ? Triple(*d.refined) : std::string("—")) << " |";
    md << "\n";
  }
  md << "\nThe paper (T1, random): initial 4.45 / 4.95 / 2.52 / 7.90, coarse 0.46 / 0.81 / 2.43 / "
        "2.78, fine 0.21 / 0.32 / 1.32 / 1.45; T2 (unseen gantry), fine 0.36 / 1.88 / 2.83; "
        "static protocol, fine 0.21 / 0.35 / 1.33.\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Digest& d = digests[i];
    md << "\n## " << rows[i].label << "\n\nDataset `" << d.dataset << "`, model `" << d.model
       << "`, " << d.protocol << " protocol, " << d.samples << " samples ([report]("
       << link(rows[i].folder, "report.md") << "), [report.json]("
       << link(rows[i].folder, "report.json") << ")).\n";
    if (!d.temporal.empty()) {
      md << "\nFine total error against the number of consecutive frames averaged: ";
      for (std::size_t k = 0; k < d.temporal.size(); ++k)
        md << (k ? ", " : "") << d.temporal[k].first << ": " << F(d.temporal[k].second) << " deg";
      md << ".\n";
    }
    if (o.pictures) {
      for (const char* pic : {"histograms.png", "static.png", "temporal.png", "overlay-0.png"}) {
        if (fs::exists(fs::path(rows[i].folder) / pic))
          md << "\n![" << rows[i].label << ": " << pic << "](" << link(rows[i].folder, pic)
             << ")\n";
      }
    }
  }
  return md.str();
}

}  // namespace radcam::eval
