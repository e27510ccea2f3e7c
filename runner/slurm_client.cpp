#include "runner/slurm_client.h"

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

#include "runner/process.h"

namespace furrow::cli {

namespace {
std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t a = 0;
  while (a < s.size() && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  return s.substr(a);
}
std::string joined(const std::vector<std::string>& ids) {
  std::string out;
  for (auto& id : ids) out += (out.empty() ? "" : ",") + id;
  return out;
}
}  // namespace

bool SlurmClient::available() { return on_path("sbatch") && on_path("squeue") && on_path("scancel"); }

std::string SlurmClient::submit(const std::vector<std::string>& args, const std::filesystem::path& script) const {
  std::vector<std::string> argv{"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  argv.push_back(script.string());
  const ProcessResult r = run_process(argv);
  const std::string out = trim(r.out);
  if (r.code != 0 || out.empty())
    throw std::runtime_error(fmt::format("sbatch refused {}: {}", script.filename().string(), trim(r.err + r.out)));
  // --parsable prints "jobid" or "jobid;cluster".
  return out.substr(0, out.find(';'));
}

std::map<std::string, SlurmTask> SlurmClient::queue(const std::vector<std::string>& ids) const {
  std::map<std::string, SlurmTask> out;
  if (ids.empty()) return out;
  // -r: an array's pending tasks one per line; %i: "123" or "123_4".
  const ProcessResult r = run_process({"squeue", "-h", "-r", "--states=all", "--jobs=" + joined(ids), "-o", "%i|%T|%N|%r"});
  if (r.code != 0) {
    // squeue refuses a list whose ids have all left the controller.
    if (r.err.find("Invalid job id") != std::string::npos) return out;
    throw std::runtime_error("squeue failed: " + trim(r.err));
  }
  std::istringstream lines(r.out);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string part;
    while (std::getline(ss, part, '|')) f.push_back(trim(part));
    if (f.size() < 2) continue;
    SlurmTask t;
    t.state = f[1];
    if (f.size() > 2 && f[2] != "(null)") t.host = f[2];
    if (f.size() > 3 && f[3] != "None") t.reason = f[3];
    out[f[0]] = t;
  }
  return out;
}

void SlurmClient::cancel(const std::vector<std::string>& ids) const {
  if (ids.empty()) return;
  std::vector<std::string> argv{"scancel"};
  argv.insert(argv.end(), ids.begin(), ids.end());
  run_process(argv);  // an id that has ended already is no error worth stopping for
}

std::optional<std::string> SlurmClient::final_state(const std::string& id) const {
  const ProcessResult r = run_process({"scontrol", "-o", "show", "job", id});
  if (r.code != 0) return std::nullopt;
  const auto at = r.out.find("JobState=");
  if (at == std::string::npos) return std::nullopt;
  const auto end = r.out.find_first_of(" \n", at);
  return r.out.substr(at + 9, end == std::string::npos ? std::string::npos : end - at - 9);
}

}  // namespace furrow::cli
