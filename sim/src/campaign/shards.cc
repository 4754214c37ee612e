#include "cbfnav/sim/campaign/shards.h"

#include <functional>
#include <map>
#include <set>

#include "cbfnav/sim/campaign/runner.h"

namespace cbfnav::sim {
namespace {

std::string Join(const std::vector<std::string>& parts, const char* separator) {
  std::string text;
  for (const std::string& part : parts) text += (text.empty() ? "" : separator) + part;
  return text;
}

// "3, 7 and 12", at most `shown` of them.
std::string RunList(const std::vector<int>& runs, std::size_t shown = 10) {
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < runs.size() && k < shown; ++k) parts.push_back(std::to_string(runs[k]));
  std::string text = Join(parts, ", ");
  if (runs.size() > shown) text += " and " + std::to_string(runs.size() - shown) + " more";
  return text;
}

std::string ShardName(const ShardFolder& s) {
  return s.folder + " (shard " + std::to_string(s.identity.shard) + "/" +
         std::to_string(s.identity.shards) + ")";
}

// "the shards mix seeds: 1 (a, b), 2 (c)" when the shards disagree on `what`.
void CheckSame(const std::vector<ShardFolder>& shards, const char* what,
               const std::function<std::string(const ShardIdentity&)>& value,
               std::vector<std::string>* problems) {
  std::map<std::string, std::vector<std::string>> folders_of;
  for (const ShardFolder& s : shards) folders_of[value(s.identity)].push_back(s.folder);
  if (folders_of.size() < 2) return;
  std::vector<std::string> groups;
  for (const auto& [v, folders] : folders_of) {
    groups.push_back("'" + v + "' (" + Join(folders, ", ") + ")");
  }
  problems->push_back(std::string("the shards mix ") + what + ": " + Join(groups, ", "));
}

void CheckRuns(const ShardFolder& s, std::vector<std::string>* problems) {
  const ShardIdentity& id = s.identity;
  std::map<int, int> count;
  for (const RunOutcome& r : s.runs) ++count[r.index];
  const std::vector<int> expected = ShardIndices(id.runs, id.shard, id.shards);
  const std::set<int> wanted(expected.begin(), expected.end());
  std::vector<int> missing, doubled, foreign;
  for (const int i : expected) {
    if (!count.count(i)) missing.push_back(i);
  }
  for (const auto& [i, n] : count) {
    if (!wanted.count(i)) foreign.push_back(i);
    if (n > 1) doubled.push_back(i);
  }
  const std::string name = ShardName(s);
  if (!missing.empty()) problems->push_back(name + ": runs.csv lacks run(s) " + RunList(missing));
  if (!doubled.empty()) problems->push_back(name + ": run(s) " + RunList(doubled) + " twice");
  if (!foreign.empty()) {
    problems->push_back(name + ": run(s) " + RunList(foreign) + " are not runs of this shard");
  }
}

}  // namespace

std::string CheckShards(const std::vector<ShardFolder>& shards) {
  if (shards.empty()) return "no shards given";
  std::vector<std::string> problems;
  CheckSame(shards, "campaign files (sha256 of the content)",
            [](const ShardIdentity& i) { return i.campaign_sha256; }, &problems);
  CheckSame(shards, "mission files (sha256 of the content)",
            [](const ShardIdentity& i) { return i.mission_sha256; }, &problems);
  CheckSame(shards, "seeds", [](const ShardIdentity& i) { return std::to_string(i.seed); },
            &problems);
  CheckSame(shards, "run counts", [](const ShardIdentity& i) { return std::to_string(i.runs); },
            &problems);
  CheckSame(shards, "sensing", [](const ShardIdentity& i) { return i.sensing; }, &problems);
  CheckSame(shards, "filters", [](const ShardIdentity& i) { return i.filter; }, &problems);
  CheckSame(shards, "robust locks (mission.robust_margin.enabled)",
            [](const ShardIdentity& i) { return std::string(i.robust_lock ? "on" : "off"); },
            &problems);
  CheckSame(shards, "backends", [](const ShardIdentity& i) { return i.backend; }, &problems);
  CheckSame(shards, "fallback backends",
            [](const ShardIdentity& i) { return i.fallback_backend; }, &problems);
  CheckSame(shards, "barriers", [](const ShardIdentity& i) {
    return i.ascending_barrier + " / " + i.descending_barrier;
  }, &problems);
  CheckSame(shards, "shard counts n",
            [](const ShardIdentity& i) { return std::to_string(i.shards); }, &problems);
  if (!problems.empty()) return Join(problems, "; ");

  const int n = shards.front().identity.shards;
  std::map<int, std::vector<std::string>> folders_of;
  for (const ShardFolder& s : shards) {
    if (s.identity.shard < 0 || s.identity.shard >= n) {
      problems.push_back(ShardName(s) + ": not a shard of " + std::to_string(n));
      continue;
    }
    folders_of[s.identity.shard].push_back(s.folder);
  }
  std::vector<int> missing;
  for (int i = 0; i < n; ++i) {
    const auto it = folders_of.find(i);
    if (it == folders_of.end()) {
      missing.push_back(i);
    } else if (it->second.size() > 1) {
      problems.push_back("shard " + std::to_string(i) + "/" + std::to_string(n) + " is given " +
                         std::to_string(it->second.size()) + " times (" +
                         Join(it->second, ", ") + ")");
    }
  }
  if (!missing.empty()) {
    std::vector<std::string> names;
    for (const int i : missing) names.push_back(std::to_string(i) + "/" + std::to_string(n));
    problems.push_back("shard(s) " + Join(names, ", ") + " missing");
  }
  for (const ShardFolder& s : shards) CheckRuns(s, &problems);
  return Join(problems, "; ");
}

}  // namespace cbfnav::sim
