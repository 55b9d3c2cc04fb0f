#pragma once

// One table over several evaluation report folders (report.json each): what the demo's index,
// the generalisation study and a user comparing models read first.

#include <string>
#include <vector>

namespace radcam::eval {

struct ReportRow {
  std::string label;   // the row's name, e.g. "T1 random"
  std::string folder;  // the report folder (holds report.json)
};

struct CompareOptions {
  std::string title = "radcam evaluation reports";
  // Links and pictures are written relative to this folder (where the table will live).
  std::string relative_to = ".";
  bool pictures = true;  // embed each report's histograms.png (and temporal.png)
};

// Markdown: one row per report with its protocol, samples and the mean absolute errors of the
// initial, coarse and fine stages in degrees, the fine stage's total as a share of the initial,
// the refined stage where any report has one (radcam eval --refine), and links to each report.
// Throws radcam::Error naming the file when a report.json is missing, unparsable or lacks a field.
std::string CompareReports(const std::vector<ReportRow>& rows, const CompareOptions& options);

}  // namespace radcam::eval
