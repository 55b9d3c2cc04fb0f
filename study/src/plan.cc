#include "radcam/study/plan.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>

#include "radcam/core/error.h"
#include "radcam/core/file.h"

namespace radcam::study {
namespace {

namespace fs = std::filesystem;

bool IsVariableName(const std::string& s) {
  return !s.empty() && !std::isdigit(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
         });
}

// NAME=VALUE into its parts; false when it is not one.
bool SplitAssignment(const std::string& a, std::string* name, std::string* value) {
  const auto eq = a.find('=');
  if (eq == std::string::npos || !IsVariableName(a.substr(0, eq))) return false;
  *name = a.substr(0, eq);
  *value = a.substr(eq + 1);
  return true;
}

// Every ${NAME} of text; false (with *bad the offending text) for an unclosed or empty one.
bool References(const std::string& text, std::vector<std::string>* names, std::string* bad) {
  for (std::size_t at = text.find("${"); at != std::string::npos; at = text.find("${", at + 2)) {
    const auto close = text.find('}', at);
    const std::string name = close == std::string::npos ? "" : text.substr(at + 2, close - at - 2);
    if (!IsVariableName(name)) {
      *bad = text.substr(at, close == std::string::npos ? std::string::npos : close - at + 1);
      return false;
    }
    names->push_back(name);
  }
  return true;
}

std::string Substitute(const std::string& text, const std::map<std::string, std::string>& vars) {
  std::string out;
  std::size_t from = 0;
  for (std::size_t at = text.find("${"); at != std::string::npos; at = text.find("${", from)) {
    const auto close = text.find('}', at);
    out += text.substr(from, at - from) + vars.at(text.substr(at + 2, close - at - 2));
    from = close + 1;
  }
  return out + text.substr(from);
}

// Calls f(key, text) for every string of the plan that may hold ${NAME}, keyed as in the file;
// P is Plan or const Plan, so that validation reads and expansion rewrites the same list.
template <class P, class F>
void ForEachText(P& p, F f) {
  for (std::size_t i = 0; i < p.steps.size(); ++i) {
    const std::string k = "steps[" + std::to_string(i) + "].";
    f(k + "title", p.steps[i].title);
    for (std::size_t j = 0; j < p.steps[i].run.size(); ++j) {
      f(k + "run[" + std::to_string(j) + "]", p.steps[i].run[j]);
    }
    f(k + "creates", p.steps[i].creates);
  }
  for (std::size_t i = 0; i < p.index.size(); ++i) {
    const std::string k = "index[" + std::to_string(i) + "].";
    f(k + "include", p.index[i].include);
    f(k + "markdown", p.index[i].markdown);
    f(k + "say", p.index[i].say);
    f(k + "excerpt", p.index[i].excerpt);
  }
}

Plan ReadPlan(const ConfigDocument& doc) {
  Plan plan;
  doc.Read(&plan);
  const Validator v;
  plan.Validate(v);
  if (!v.ok()) doc.ThrowInvalid(v);
  return plan;
}

}  // namespace

void Plan::Validate(const Validator& v) const {
  if (!IsPlainName(name))
    v.Fail("name", " must be letters, digits, '-', '_' or '.', got '" + name + "'");
  std::set<std::string> declared = {"out"};
  for (std::size_t i = 0; i < variables.size(); ++i) {
    std::string n, value;
    const std::string key = "variables[" + std::to_string(i) + "]";
    if (!SplitAssignment(variables[i], &n, &value)) {
      v.Fail(key, " must be NAME=VALUE (NAME: letters, digits, '_'), got '" + variables[i] + "'");
    } else if (!declared.insert(n).second) {
      v.Fail(key,
             ": '" + n +
                 (n == "out" ? "' is the run's folder, set by the runner" : "' is declared twice"));
    }
  }
  std::set<std::string> profile_names;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const Validator pv = v.Scope("profiles[" + std::to_string(i) + "]");
    if (!IsPlainName(profiles[i].name))
      pv.Fail("name", " must be a name, got '" + profiles[i].name + "'");
    if (!profile_names.insert(profiles[i].name).second) {
      pv.Fail("name", " '" + profiles[i].name + "' is used twice");
    }
    for (std::size_t j = 0; j < profiles[i].set.size(); ++j) {
      std::string n, value;
      if (!SplitAssignment(profiles[i].set[j], &n, &value) || !declared.count(n) || n == "out") {
        pv.Fail("set[" + std::to_string(j) + "]",
                ": '" + profiles[i].set[j] + "' does not set a variable the plan declares");
      }
    }
  }
  if (steps.empty()) v.Fail("steps", " must list at least one step");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Validator sv = v.Scope("steps[" + std::to_string(i) + "]");
    if (steps[i].title.empty()) sv.Fail("title", " must not be empty");
    if (steps[i].run.empty() || steps[i].run[0].empty() || steps[i].run[0][0] == '-') {
      sv.Fail("run", " must start with a radcam command (e.g. [generate, --scenario, a9-gantry])");
    }
  }
  for (std::size_t i = 0; i < index.size(); ++i) {
    const IndexPart& p = index[i];
    const int kinds =
        !p.include.empty() + !p.markdown.empty() + !p.say.empty() + !p.excerpt.empty() + p.timings;
    if (kinds != 1) {
      v.Fail("index[" + std::to_string(i) + "]",
             ": give exactly one of include, markdown, say, excerpt and timings");
    }
    if (!p.prefixes.empty() && p.excerpt.empty()) {
      v.Fail("index[" + std::to_string(i) + "].prefixes", " belong to an excerpt");
    }
  }
  ForEachText(*this, [&](const std::string& key, const std::string& text) {
    std::vector<std::string> names;
    std::string bad;
    if (!References(text, &names, &bad)) {
      v.Fail(key, ": '" + bad + "' is not a ${NAME} reference");
      return;
    }
    for (const std::string& n : names) {
      if (!declared.count(n)) {
        v.Fail(key, ": ${" + n + "} is not a variable of the plan (declare it in variables)");
      }
    }
  });
}

std::vector<std::string> BuiltinPlans() { return YamlNamesIn(RADCAM_EXPERIMENT_DIR); }

Plan LoadPlan(const std::string& name_or_path) {
  const std::string path = FileOrShipped(name_or_path, RADCAM_EXPERIMENT_DIR, "plan", "shipped");
  return ReadPlan(ConfigDocument::FromFile(path));
}

Plan ParsePlan(const std::string& yaml, const std::string& origin) {
  return ReadPlan(ConfigDocument::FromString(yaml, origin));
}

Plan Expand(const Plan& plan, const std::string& out, const std::string& profile,
            const std::vector<std::string>& sets) {
  std::map<std::string, std::string> vars;
  std::string n, value;
  for (const std::string& a : plan.variables) {
    if (SplitAssignment(a, &n, &value)) vars[n] = value;
  }
  std::vector<std::string> assignments;
  if (!profile.empty()) {
    const auto p = std::find_if(plan.profiles.begin(), plan.profiles.end(),
                                [&](const PlanProfile& x) { return x.name == profile; });
    if (p == plan.profiles.end()) {
      std::string list;
      for (const PlanProfile& x : plan.profiles) list += (list.empty() ? "" : ", ") + x.name;
      throw Error("plan " + plan.name + " has no profile '" + profile + "' (" +
                  (list.empty() ? "it has none" : list) + ")");
    }
    assignments = p->set;
  }
  assignments.insert(assignments.end(), sets.begin(), sets.end());
  for (const std::string& a : assignments) {
    if (!SplitAssignment(a, &n, &value)) throw Error("--set '" + a + "': expected NAME=VALUE");
    if (!vars.count(n)) {
      std::string list;
      for (const auto& [name, v] : vars) list += (list.empty() ? "" : ", ") + name;
      throw Error("--set " + a + ": plan " + plan.name + " has no variable '" + n + "' (" +
                  (list.empty() ? "it has none" : list) + ")");
    }
    vars[n] = value;
  }
  vars["out"] = out;
  Plan expanded = plan;
  ForEachText(expanded,
              [&](const std::string&, std::string& text) { text = Substitute(text, vars); });
  return expanded;
}

}  // namespace radcam::study
