// The benchmark report (docs/evaluation.md): Markdown for people, JSON for scripts, both made
// from the same records and summaries. Configurations are side by side, one column each (as
// OMPL's benchmark reports planners).
#include "report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace poegrasp::eval::detail {

namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string rate(int k, int n) {
  if (n == 0) return "-";
  return std::to_string(k) + "/" + std::to_string(n) + " = " + fmt("%.1f", 100.0 * k / n) + " %";
}

std::string cell(std::string s) {
  std::string o;
  for (char c : s) {
    if (c == '|') o += "\\|";
    else if (c == '\n' || c == '\r') o += ' ';
    else o += c;
  }
  return o;
}

std::string row(const std::string& label, const std::vector<std::string>& cells) {
  std::string s = "| " + label + " |";
  for (const auto& c : cells) s += " " + cell(c) + " |";
  return s + "\n";
}

std::string header(const std::string& first, const std::vector<ResolvedConfiguration>& cs) {
  std::string s = "| " + first + " |", sep = "|---|";
  for (const auto& c : cs) {
    s += " " + c.request.name + " |";
    sep += "---|";
  }
  return s + "\n" + sep + "\n";
}

std::string verdict(bool ok, const std::string& outcome) { return ok ? "ok" : (outcome.empty() ? "-" : outcome); }

}  // namespace

std::string reportMarkdown(const ReportInput& in, const std::vector<TrialRecord>& records,
                           const std::vector<ConfigSummary>& sums) {
  const EvalOptions& o = *in.options;
  std::ostringstream md;
  const double paper = o.views == 1 ? 77.8 : 84.4;
  md << "# poegrasp benchmark: " << o.views << (o.views == 1 ? " view" : " views") << "\n\n";
  md << "The simulated version of the paper's experiment (Sec. 5.2; protocol: ../shared/docs/evaluation.md). "
        "The paper's first-choice success for this condition: "
     << fmt("%.1f", paper) << " % (Table 2).\n\n";
  if (records.size() < in.trials_total || in.interrupted)
    md << "**Partial run: " << records.size() << " of " << in.trials_total << " trials"
       << (in.interrupted ? " (interrupted)" : "") << ".** Run the same command with `--resume` to finish it.\n\n";
  md << "- Command: `" << o.command_line << "`\n";
  md << "- poegrasp version: " << POEGRASP_VERSION << "\n";
  md << "- Views: " << o.views << "; seeds: " << o.first_seed << ".." << (o.first_seed + o.seeds - 1)
     << "; objects: " << in.objects.size()
     << "; configurations: " << in.configurations.size() << "; trials: " << in.trials_total << "\n";
  md << "- Model: " << in.model_path << (in.model_learned ? " (learned from the shipped demonstrations by this run)" : "")
     << "\n";
  md << "- Wall time of this invocation: " << fmt("%.1f", in.wall_seconds) << " s (" << in.trials_run
     << " trials run, " << (records.size() >= in.trials_run ? records.size() - in.trials_run : 0)
     << " kept from an earlier run)\n";
  md << "- Trial seeds: yaw, scan seed and plan seed drawn from Rng(seed, object index); every configuration "
        "sees the same scan.\n\n";

  md << "## Summary\n\n" << header("", in.configurations);
  std::vector<std::string> c;
  auto line = [&](const std::string& label, auto f) {
    c.clear();
    for (const auto& s : sums) c.push_back(f(s));
    md << row(label, c);
  };
  line("First-choice success (Table 2)", [](const ConfigSummary& s) { return rate(s.first_success, s.trials); });
  line("1st or 2nd choice success", [](const ConfigSummary& s) { return rate(s.either_success, s.trials); });
  line("Disturbance-test success", [](const ConfigSummary& s) { return rate(s.disturbance_success, s.trials); });
  line("Penetration mean (mm)", [](const ConfigSummary& s) {
    return s.penetration_count ? fmt("%.2f", s.penetration_mean_mm) : std::string("-");
  });
  line("Penetration 95th percentile (mm)", [](const ConfigSummary& s) {
    return s.penetration_count ? fmt("%.2f", s.penetration_p95_mm) : std::string("-");
  });
  line("Planning: query densities, median / max (s)",
       [](const ConfigSummary& s) { return fmt("%.2f", s.query.median) + " / " + fmt("%.2f", s.query.max); });
  line("Planning: optimisation, median / max (s)", [](const ConfigSummary& s) {
    return fmt("%.2f", s.optimisation.median) + " / " + fmt("%.2f", s.optimisation.max);
  });
  line("Planning: total, median / max (s)",
       [](const ConfigSummary& s) { return fmt("%.2f", s.total.median) + " / " + fmt("%.2f", s.total.max); });
  line("Pipeline errors", [](const ConfigSummary& s) { return std::to_string(s.errors); });
  line("No grasp planned", [](const ConfigSummary& s) { return std::to_string(s.no_grasp); });
  md << "\nRates count every trial (an error or no grasp is a failure). Disturbance test: the first choice, "
        "after the squeeze, without table and gravity (evaluation.md). Penetration: the hand into the full mesh "
        "at the grasp pose, over trials with a grasp; 95th percentile by nearest rank.\n\n";

  std::set<std::string> types, outcomes;
  for (const auto& s : sums) {
    for (const auto& [t, n] : s.first_types) types.insert(t);
    for (const auto& [t, n] : s.outcomes) outcomes.insert(t);
  }
  md << "## First-choice grasp types (Table 3 analogue)\n\nSuccesses / times chosen first.\n\n"
     << header("Grasp type", in.configurations);
  for (const auto& t : types) {
    c.clear();
    for (const auto& s : sums) {
      const auto n = s.first_types.count(t) ? s.first_types.at(t) : 0;
      const auto k = s.first_type_successes.count(t) ? s.first_type_successes.at(t) : 0;
      c.push_back(std::to_string(k) + " / " + std::to_string(n));
    }
    md << row(t, c);
  }
  md << "\n## First-choice outcomes\n\n" << header("Outcome", in.configurations);
  for (const auto& t : outcomes) {
    c.clear();
    for (const auto& s : sums) c.push_back(std::to_string(s.outcomes.count(t) ? s.outcomes.at(t) : 0));
    md << row(t, c);
  }
  if (outcomes.count("never_lifted")) {
    md << "\nNever lifted, by the hand's contacts on the object after the squeeze and how far the object moved"
          " (more than "
       << ConfigSummary::kKnockedAwayMm << " mm: knocked away):\n\n"
       << header("Contacts", in.configurations);
    const std::pair<const char*, int ConfigSummary::*> kinds[] = {
        {"none after the squeeze, the object knocked away during the approach", &ConfigSummary::never_lifted_knocked_approach},
        {"none after the squeeze, the object knocked away by the squeeze", &ConfigSummary::never_lifted_knocked_squeeze},
        {"none after the squeeze, the object never touched (missed)", &ConfigSummary::never_lifted_missed},
        {"after the squeeze, the thumb not among them", &ConfigSummary::never_lifted_no_thumb},
        {"after the squeeze, with the thumb (the grip did not hold)", &ConfigSummary::never_lifted_with_thumb}};
    for (const auto& [label, field] : kinds) {
      c.clear();
      for (const auto& s : sums) c.push_back(std::to_string(s.*field));
      md << row(label, c);
    }
    // Records kept by --resume from older sessions, rows only where there are any: from session
    // 15 (split by the grasp pose's contacts alone) and from before it (not split).
    const std::pair<const char*, int ConfigSummary::*> legacy[] = {
        {"none after the squeeze, none at the grasp pose (stored before the displacements were recorded)",
         &ConfigSummary::never_lifted_untouched_at_grasp},
        {"none after the squeeze, some at the grasp pose (stored before the displacements were recorded)",
         &ConfigSummary::never_lifted_pushed},
        {"none after the squeeze (stored before the grasp pose's contacts were recorded)",
         &ConfigSummary::never_lifted_no_contact_unsplit}};
    for (const auto& [label, field] : legacy) {
      if (std::none_of(sums.begin(), sums.end(), [f = field](const ConfigSummary& s) { return s.*f > 0; })) continue;
      c.clear();
      for (const auto& s : sums) c.push_back(std::to_string(s.*field));
      md << row(label, c);
    }
  }

  md << "\n## Configurations\n\n";
  for (const auto& rc : in.configurations) {
    md << "- **" << rc.request.name << "**: " << rc.request.description << ". Planner graph `" << rc.planner_file
       << "`, driver graph `" << rc.driver_file << "`, hash " << rc.hash;
    std::vector<std::string> ov = rc.request.plan_overrides;
    ov.insert(ov.end(), rc.request.driver_overrides.begin(), rc.request.driver_overrides.end());
    if (!ov.empty()) {
      md << "; overrides:";
      for (const auto& x : ov) md << " `" << x << "`";
    }
    if (!rc.shares_plans_with.empty())
      md << "; same planner graph as " << rc.shares_plans_with << ", so its plans are reused (same scan, same seed)";
    md << "\n";
  }

  for (const auto& rc : in.configurations) {
    md << "\n## Trials: " << rc.request.name << "\n\n"
       << "| # | Object | Seed | Yaw (deg) | 1st type | 1st | 1st or 2nd | Disturbance | Penetration (mm) | Plan (s) | "
          "Failure reason |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : records) {
      if (r.configuration != rc.request.name) continue;
      md << "| " << r.object_index << " | " << cell(r.object) << " | " << r.seed << " | " << fmt("%.1f", r.yaw * 180 / M_PI)
         << " | " << (r.first_type.empty() ? "-" : r.first_type) << " | " << verdict(r.first_success, r.first_outcome)
         << " | " << (r.either_success ? "ok" : "failed") << " | "
         << (r.disturbance_run ? (r.disturbance_success ? "ok" : "failed") : "-") << " | "
         << (r.penetration_mm >= 0 ? fmt("%.2f", r.penetration_mm) : "-") << " | " << fmt("%.2f", r.seconds_total)
         << " | " << cell(r.failureReason()) << " |\n";
    }
  }

  if (!in.configurations.empty()) {
    const std::string main = in.configurations.front().request.name;
    for (int pass = 0; pass < 2; ++pass) {
      md << "\n## " << (pass == 0 ? "Successes" : "Failures") << " of " << main << " (first choice; Fig. "
         << (pass == 0 ? "10" : "11") << ")\n\n";
      bool any = false;
      for (const auto& r : records) {
        if (r.configuration != main || r.first_success != (pass == 0)) continue;
        any = true;
        md << "- " << cell(r.object) << ", seed " << r.seed << ": "
           << (pass == 0 ? r.first_type : cell(r.failureReason())) << "\n";
        if (!r.picture.empty()) md << "\n  ![" << cell(r.object) << " seed " << r.seed << "](" << r.picture << ")\n\n";
      }
      if (!any) md << "None.\n";
    }
  }

  md << "\n## Objects\n\n";
  for (std::size_t i = 0; i < in.objects.size(); ++i)
    md << "- " << i << ": " << in.objects[i].name << " (" << in.objects[i].source
       << (in.objects[i].bare_mesh ? ", bare mesh" : "") << ")\n";
  return md.str();
}

std::string reportJson(const ReportInput& in, const std::vector<TrialRecord>& records,
                       const std::vector<ConfigSummary>& sums) {
  const EvalOptions& o = *in.options;
  nlohmann::json j;
  j["format"] = "poegrasp-evaluation";
  j["format_version"] = 1;
  j["poegrasp_version"] = POEGRASP_VERSION;
  j["command_line"] = o.command_line;
  j["views"] = o.views;
  j["seeds"] = in.seeds;
  j["model_path"] = in.model_path;
  j["model_learned"] = in.model_learned;
  j["paper_first_choice_success"] = o.views == 1 ? 0.778 : 0.844;
  j["trials_total"] = in.trials_total;
  j["trials_recorded"] = records.size();
  j["trials_run"] = in.trials_run;
  j["complete"] = records.size() == in.trials_total && !in.interrupted;
  j["interrupted"] = in.interrupted;
  j["wall_seconds"] = in.wall_seconds;
  j["objects"] = nlohmann::json::array();
  for (std::size_t i = 0; i < in.objects.size(); ++i)
    j["objects"].push_back({{"index", i}, {"name", in.objects[i].name}, {"source", in.objects[i].source},
                            {"bare_mesh", in.objects[i].bare_mesh}});
  j["configurations"] = nlohmann::json::array();
  for (const auto& rc : in.configurations)
    j["configurations"].push_back({{"name", rc.request.name},
                                   {"description", rc.request.description},
                                   {"preset", rc.request.config.empty() ? rc.request.preset : ""},
                                   {"config", rc.request.config},
                                   {"plan_overrides", rc.request.plan_overrides},
                                   {"driver_overrides", rc.request.driver_overrides},
                                   {"hash", rc.hash},
                                   {"shares_plans_with", rc.shares_plans_with},
                                   {"planner_file", rc.planner_file},
                                   {"driver_file", rc.driver_file},
                                   {"planner_yaml", rc.planner_yaml},
                                   {"driver_yaml", rc.driver_yaml}});
  j["summaries"] = nlohmann::json::object();
  auto ts = [](const TimeStats& t) { return nlohmann::json{{"median", t.median}, {"max", t.max}}; };
  for (const auto& s : sums) {
    nlohmann::json x;
    x["trials"] = s.trials;
    x["first_choice_successes"] = s.first_success;
    x["first_choice_rate"] = s.trials ? double(s.first_success) / s.trials : 0.0;
    x["either_choice_successes"] = s.either_success;
    x["either_choice_rate"] = s.trials ? double(s.either_success) / s.trials : 0.0;
    x["disturbance_successes"] = s.disturbance_success;
    x["disturbance_rate"] = s.trials ? double(s.disturbance_success) / s.trials : 0.0;
    x["errors"] = s.errors;
    x["no_grasp"] = s.no_grasp;
    x["penetration_count"] = s.penetration_count;
    x["penetration_mean_mm"] = s.penetration_mean_mm;
    x["penetration_p95_mm"] = s.penetration_p95_mm;
    x["first_choice_types"] = s.first_types;
    x["first_choice_type_successes"] = s.first_type_successes;
    x["outcomes"] = s.outcomes;
    x["never_lifted_contacts"] = {{"knocked_away_approach", s.never_lifted_knocked_approach},
                                  {"knocked_away_squeeze", s.never_lifted_knocked_squeeze},
                                  {"missed", s.never_lifted_missed},
                                  {"untouched_at_grasp_pose", s.never_lifted_untouched_at_grasp},
                                  {"pushed_out", s.never_lifted_pushed},
                                  {"without_thumb", s.never_lifted_no_thumb},
                                  {"with_thumb", s.never_lifted_with_thumb},
                                  {"no_contact_unsplit", s.never_lifted_no_contact_unsplit}};
    x["seconds_query"] = ts(s.query);
    x["seconds_optimisation"] = ts(s.optimisation);
    x["seconds_total"] = ts(s.total);
    j["summaries"][s.configuration] = x;
  }
  j["records"] = nlohmann::json::array();
  for (const auto& r : records) j["records"].push_back(nlohmann::json::parse(recordToJson(r)));
  return j.dump(2) + "\n";
}

}  // namespace poegrasp::eval::detail
