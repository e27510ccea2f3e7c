#include "runner/diff/diff_page.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "base/io/atomic_file.h"
#include "base/io/file_extension.h"
#include "runner/report/page_text.h"

namespace furrow {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::string shown(const std::optional<std::string>& v) { return v ? report::html_escape(*v) : "<i>none</i>"; }

bool is_picture(const std::string& f) {
  const std::string e = lower_extension(f);
  return e == ".png" || e == ".jpg" || e == ".jpeg";
}

// Output name (@variant) -> its picture files, from a run.json.
std::map<std::string, std::vector<std::string>> pictures_of(const json& run) {
  std::map<std::string, std::vector<std::string>> out;
  if (!run.contains("outputs") || !run["outputs"].is_array()) return out;
  for (const json& o : run["outputs"]) {
    const std::string name = output_name(o);
    if (!o.contains("files") || !o["files"].is_array()) continue;
    for (const json& f : o["files"])
      if (f.is_string() && is_picture(f.get<std::string>())) out[name].push_back(f.get<std::string>());
  }
  return out;
}

std::string rows(const std::vector<ValueChange>& changes) {
  std::string s;
  for (const ValueChange& c : changes) s += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", report::html_escape(c.name), shown(c.a), shown(c.b));
  return s;
}

}  // namespace

fs::path write_diff_page(const fs::path& dir, const fs::path& run_a, const fs::path& run_b, const RunRecord& record_a,
                         const RunRecord& record_b, const RunDiff& d) {
  fs::create_directories(dir);
  const fs::path to_a = fs::relative(fs::absolute(run_a), fs::absolute(dir)), to_b = fs::relative(fs::absolute(run_b), fs::absolute(dir));
  const std::string na = run_a.filename().string(), nb = run_b.filename().string();
  std::string h = fmt::format(R"(<!doctype html>
<html><head><meta charset="utf-8"><title>furrow diff {0} {1}</title>
<style>body{{font:14px sans-serif;margin:1.5em;color:#222}} table{{border-collapse:collapse;margin:.5em 0}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}} td.n{{text-align:right;font-family:monospace}}
.pair{{display:flex;gap:8px;flex-wrap:wrap}} .pair figure{{margin:0}} .pair img{{max-width:440px;border:1px solid #ccc}}
figcaption{{font-size:12px;color:#555}} .same{{color:#777}}</style></head><body>
<h1>furrow diff <a href="{2}/index.html">{0}</a> <a href="{3}/index.html">{1}</a></h1>
)", report::html_escape(na), report::html_escape(nb), report::html_escape(to_a.generic_string()), report::html_escape(to_b.generic_string()));
  if (d.identical()) h += "<p>The runs are the same: same graph, vars, params and values.</p>\n";
  std::vector<ValueChange> causes;
  if (d.graph) causes.push_back(*d.graph);
  if (d.version) causes.push_back(*d.version);
  for (const auto& v : d.vars) causes.push_back(v);
  for (const auto& s : d.sets) causes.push_back({"--set " + s.name, s.a ? "given" : "", s.b ? "given" : ""});
  if (!causes.empty())
    h += fmt::format("<h2>What was run differently</h2>\n<table><tr><th></th><th>{}</th><th>{}</th></tr>\n{}</table>\n", report::html_escape(na), report::html_escape(nb),
                     rows(causes));
  std::string params, below;
  for (const NodeChange& n : d.nodes) {
    if (n.below()) below += fmt::format("<li>{} <span class=same>({})</span></li>\n", report::html_escape(n.id), report::html_escape(n.type));
    for (const ValueChange& p : n.params)
      params += fmt::format("<tr><td>{}.{}</td><td>{}</td><td>{}</td></tr>\n", report::html_escape(n.id), report::html_escape(p.name), shown(p.a), shown(p.b));
  }
  if (!params.empty())
    h += fmt::format("<h2>Nodes given other params</h2>\n<table><tr><th></th><th>{}</th><th>{}</th></tr>\n{}</table>\n", report::html_escape(na), report::html_escape(nb), params);
  if (!below.empty()) h += "<h2>Nodes below a change</h2>\n<p>An input differs; their own params do not.</p>\n<ul>\n" + below + "</ul>\n";
  h += fmt::format("<p class=same>{} node(s) the same in both.</p>\n", d.same_nodes);

  std::string metrics;
  for (const MetricChange& m : d.metrics) {
    if (m.a == m.b) continue;
    const auto rel = m.relative();
    metrics += fmt::format("<tr><td>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td><td class=n>{}</td></tr>\n", report::html_escape(m.name),
                           m.a ? fmt::format("{:.6g}", *m.a) : "-", m.b ? fmt::format("{:.6g}", *m.b) : "-",
                           m.a && m.b ? fmt::format("{:+.4g}", m.change()) : "", rel ? fmt::format("{:+.1f}%", 100 * *rel) : "");
  }
  if (!metrics.empty())
    h += fmt::format("<h2>Metrics that changed</h2>\n<table><tr><th>metric</th><th>{}</th><th>{}</th><th>change</th><th>relative</th></tr>\n{}</table>\n",
                     report::html_escape(na), report::html_escape(nb), metrics);

  // Pictures of the outputs that differ, side by side.
  const auto pa = pictures_of(record_a.run), pb = pictures_of(record_b.run);
  std::string pictures;
  for (const std::string& name : d.outputs) {
    const auto ia = pa.find(name), ib = pb.find(name);
    if (ia == pa.end() || ib == pb.end()) continue;
    std::vector<std::string> files = ia->second;
    std::sort(files.begin(), files.end());
    std::vector<std::string> picked;
    for (size_t k : {size_t(0), files.size() / 2, files.size() - 1})
      if (std::find(picked.begin(), picked.end(), files[k]) == picked.end()) picked.push_back(files[k]);
    std::set<std::string> in_b(ib->second.begin(), ib->second.end());
    pictures += fmt::format("<h3>{}</h3>\n", report::html_escape(name));
    for (const std::string& f : picked) {
      pictures += "<div class=pair>";
      pictures += fmt::format("<figure><img src=\"{}\"><figcaption>{}: {}</figcaption></figure>", report::html_escape((to_a / f).generic_string()), report::html_escape(na), report::html_escape(f));
      if (in_b.count(f))
        pictures += fmt::format("<figure><img src=\"{}\"><figcaption>{}: {}</figcaption></figure>", report::html_escape((to_b / f).generic_string()), report::html_escape(nb), report::html_escape(f));
      pictures += "</div>\n";
    }
  }
  if (!pictures.empty()) h += "<h2>Pictures that differ</h2>\n" + pictures;
  h += "</body></html>\n";
  const fs::path page = dir / "index.html";
  write_file_atomic(page, h);
  return page;
}

}  // namespace furrow
