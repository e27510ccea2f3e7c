#include "runner/report/graph_drawing.h"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "base/io/atomic_file.h"
#include "graph/api/hash.h"
#include "runner/process.h"
#include "runner/report/page_text.h"

namespace fs = std::filesystem;

namespace furrow::report {

namespace {

// Lays out dot text as SVG (without the XML prolog), cached as
// graph-CHECKSUM.svg in `assets`; `used` collects the cache files kept.
class Layouts {
 public:
  Layouts(const fs::path& assets, const std::function<void(const std::string&)>& warn) : assets_(assets), warn_(warn) {}

  std::string svg(const std::string& dot_text, const std::string& what) {
    const fs::path cached = assets_ / fmt::format("graph-{:016x}.svg", checksum64(dot_text.data(), dot_text.size()));
    used_.insert(cached.filename().string());
    std::error_code ec;
    if (fs::exists(cached, ec)) return read_text(cached);
    if (!cli::on_path("dot")) {
      if (!said_missing_) warn_("Graphviz's dot is not on PATH (Debian package graphviz): the page shows no graph");
      said_missing_ = true;
      return "<p class=\"note\">Graphviz (dot) is not installed: no graph drawn. graph.dot is in the run folder.</p>";
    }
    const fs::path input = assets_ / "graph-input.dot";
    write_file_atomic(input, dot_text);
    const auto r = cli::run_process({"dot", "-Tsvg", input.string()});
    fs::remove(input, ec);
    if (r.code != 0) {
      warn_(fmt::format("{}: dot failed: {}", what, r.err));
      return "<p class=\"note\">Graphviz could not lay out " + html_escape(what) + ".</p>";
    }
    const auto at = r.out.find("<svg");
    const std::string svg = at == std::string::npos ? r.out : r.out.substr(at);
    write_file_atomic(cached, svg);
    return svg;
  }

  // Drawings cached for an earlier plan or status, gone.
  void forget_unused() const {
    std::error_code ec;
    for (auto& e : fs::directory_iterator(assets_, ec)) {
      const std::string name = e.path().filename().string();
      // graph.svg: the one drawing pages cached before there were several.
      if ((name.rfind("graph-", 0) == 0 || name == "graph.svg") && e.path().extension() == ".svg" && !used_.count(name))
        fs::remove(e.path(), ec);
    }
  }

 private:
  fs::path assets_;
  const std::function<void(const std::string&)>& warn_;
  std::set<std::string> used_;
  bool said_missing_ = false;
};

}  // namespace

std::string graph_html(const fs::path& run_dir, const fs::path& assets, const std::function<void(const std::string&)>& warn) {
  const fs::path dot = run_dir / "graph.dot", views_file = run_dir / "graph_views.json";
  Layouts layouts(assets, warn);
  std::string html;
  nlohmann::json views;
  if (fs::exists(views_file)) {
    try {
      views = nlohmann::json::parse(read_text(views_file));
    } catch (const nlohmann::json::exception& e) {
      warn(fmt::format("{}: not readable JSON ({}): the whole graph drawn instead", views_file.string(), e.what()));
    }
  }
  if (views.is_object() && views.size() > 1 && views.contains("")) {
    html = "<p class=\"legend\">Each include is a box: click it (or its name below) to open its own drawing.</p>\n" +
           layouts.svg(views[""].get<std::string>(), "the graph's overview");
    for (auto& [prefix, text] : views.items()) {
      if (prefix.empty()) continue;
      html += fmt::format("\n<details class=\"include-graph\" id=\"graph-{0}\"><summary>{0}</summary>\n{1}</details>", html_escape(prefix),
                          layouts.svg(text.get<std::string>(), "include " + prefix));
    }
  } else if (fs::exists(dot)) {
    html = layouts.svg(read_text(dot), dot.string());
  } else {
    html = "<p class=\"note\">No graph.dot in this run folder (written by furrow run).</p>";
  }
  layouts.forget_unused();
  return html;
}

}  // namespace furrow::report
