#include "runner/cluster_records.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/io/atomic_file.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace furrow::cli {

fs::path slurm_dir(const fs::path& run_dir) { return run_dir / "slurm"; }
fs::path results_dir(const fs::path& run_dir) { return slurm_dir(run_dir) / "results"; }

void write_task_record(const fs::path& dir, const TaskRecord& r) {
  json j;
  j["job"] = r.job;
  j["host"] = r.host;
  j["seconds"] = r.seconds;
  j["status"] = r.status;
  json nodes = json::array();
  for (auto& n : r.nodes) {
    json nj;
    nj["id"] = n.id;
    nj["status"] = n.status;
    nj["seconds"] = n.seconds;
    nj["frames"] = n.frames;
    nj["frames_reused"] = n.frames_reused;
    nj["sequence_frames"] = n.sequence_frames;
    nj["partial"] = n.partial;
    if (!n.error.empty()) nj["error"] = n.error;
    if (!n.ranks.empty()) nj["ranks"] = n.ranks;
    nodes.push_back(nj);
  }
  j["nodes"] = nodes;
  fs::create_directories(dir);
  write_file_atomic(dir / (r.job + ".json"), j.dump(2) + "\n");
}

std::optional<TaskRecord> read_task_record(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    json j = json::parse(in);
    TaskRecord r;
    r.job = j.at("job").get<std::string>();
    r.host = j.value("host", "");
    r.seconds = j.value("seconds", 0.0);
    r.status = j.at("status").get<std::string>();
    for (auto& nj : j.at("nodes")) {
      NodeOutcome n;
      n.id = nj.at("id").get<std::string>();
      n.status = nj.at("status").get<std::string>();
      n.seconds = nj.value("seconds", 0.0);
      n.frames = nj.value("frames", size_t(0));
      n.frames_reused = nj.value("frames_reused", size_t(0));
      n.sequence_frames = nj.value("sequence_frames", size_t(0));
      n.partial = nj.value("partial", false);
      n.error = nj.value("error", "");
      n.ranks = nj.value("ranks", std::vector<std::string>{});
      r.nodes.push_back(n);
    }
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // written by rename: a broken one is not ours (or a disk fault); the job counts as ended without one
  }
}

void write_submission(const fs::path& run_dir, const Submission& s) {
  json j;
  j["graph"] = s.graph;
  j["graph_hash"] = s.graph_hash;
  j["cache"] = s.cache;
  j["submitted"] = s.submitted;
  j["sets"] = s.sets;
  j["plugins"] = s.plugins;
  json jobs = json::array();
  for (auto& sj : s.jobs) {
    json x;
    x["name"] = sj.name;
    x["id"] = sj.id;
    x["nodes"] = sj.nodes;
    x["keys"] = sj.keys;
    x["tasks"] = sj.tasks;
    x["frames_per_task"] = sj.frames_per_task;
    if (sj.frames) x["frames"] = *sj.frames;
    x["after"] = sj.after;
    x["log"] = sj.log;
    jobs.push_back(x);
  }
  j["jobs"] = jobs;
  fs::create_directories(slurm_dir(run_dir));
  write_file_atomic(slurm_dir(run_dir) / "submission.json", j.dump(2) + "\n");
}

std::optional<Submission> read_submission(const fs::path& run_dir) {
  const fs::path file = slurm_dir(run_dir) / "submission.json";
  if (!fs::exists(file)) return std::nullopt;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot be read");
  try {
    json j = json::parse(in);
    Submission s;
    s.graph = j.at("graph").get<std::string>();
    s.graph_hash = j.value("graph_hash", "");
    s.cache = j.at("cache").get<std::string>();
    s.submitted = j.value("submitted", "");
    s.sets = j.value("sets", std::vector<std::string>{});
    s.plugins = j.value("plugins", std::vector<std::string>{});
    for (auto& x : j.at("jobs")) {
      SubmittedJob sj;
      sj.name = x.at("name").get<std::string>();
      sj.id = x.at("id").get<std::string>();
      sj.nodes = x.at("nodes").get<std::vector<std::string>>();
      sj.keys = x.value("keys", std::vector<std::string>{});
      sj.tasks = x.value("tasks", size_t(0));
      sj.frames_per_task = x.value("frames_per_task", size_t(0));
      if (x.contains("frames")) sj.frames = x["frames"].get<size_t>();
      sj.after = x.value("after", std::vector<std::string>{});
      sj.log = x.value("log", "");
      s.jobs.push_back(sj);
    }
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a Furrow submission record: {}", file.string(), e.what()));
  }
}

std::vector<std::string> task_ids(const SubmittedJob& j) {
  if (j.tasks == 0) return {j.id};
  std::vector<std::string> out;
  for (size_t t = 0; t < j.tasks; ++t) out.push_back(fmt::format("{}_{}", j.id, t));
  return out;
}

std::string tail_of(const fs::path& file, size_t lines) {
  std::ifstream in(file);
  if (!in) return "";
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line)) all.push_back(line);
  std::string out;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += all[i] + "\n";
  return out;
}

}  // namespace furrow::cli
