#include "runner/report/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "base/io/atomic_file.h"
#include "base/io/file_extension.h"
#include "graph/store/cache.h"
#include "graph/api/hash.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/mesh.h"
#include "runner/process.h"
#include "runner/report/base64.h"
#include "runner/report/graph_drawing.h"
#include "runner/report/page_text.h"
#include "runner/report/media.h"
#include "runner/report/mesh_preview.h"
#include "runner/report/pick_page.h"
#include "runner/report/three_vendor.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace furrow::report {

namespace {

json read_json(const fs::path& f) {
  try {
    return json::parse(read_text(f));
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not valid JSON ({})", f.string(), e.what()));
  }
}

// A name safe as a file name and an HTML id.
std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return o;
}

enum class Kind { Picture, Video, Mesh, Gltf, Table, Other };

Kind kind_of(const fs::path& f) {
  const std::string e = lower_extension(f);
  if (e == ".png" || e == ".jpg" || e == ".jpeg") return Kind::Picture;
  if (e == ".avi" || e == ".mp4" || e == ".mkv" || e == ".webm" || e == ".mov") return Kind::Video;
  if (e == ".obj" || e == ".ply") return Kind::Mesh;
  if (e == ".glb") return Kind::Gltf;
  if (e == ".csv") return Kind::Table;
  return Kind::Other;
}

// A sequence exports NAME/000123.ext: the frame is the stem.
std::optional<size_t> frame_of(const fs::path& f) {
  static const std::regex six("[0-9]{6}");
  const std::string stem = f.stem().string();
  if (!std::regex_match(stem, six)) return std::nullopt;
  return size_t(std::stoul(stem));
}

// A numeric CSV as Table::to_csv writes it (no quoted commas in numbers).
json read_csv_table(const fs::path& f) {
  std::istringstream in(read_text(f));
  std::string line;
  json cols = json::array(), rows = json::array();
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) out.push_back(cell);
    return out;
  };
  if (std::getline(in, line))
    for (auto& c : split(line)) cols.push_back(c);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    json row = json::array();
    for (auto& c : split(line)) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (end != c.c_str() && *end == '\0') row.push_back(v);
      else row.push_back(c);
    }
    rows.push_back(row);
  }
  return {{"columns", cols}, {"rows", rows}};
}

// Up to `n` of `count` frames, evenly spaced, the first and last included.
std::vector<size_t> sample_frames(size_t count, size_t n) {
  std::vector<size_t> out;
  if (count == 0 || n == 0) return out;
  if (count <= n) {
    for (size_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  for (size_t k = 0; k < n; ++k) {
    const size_t f = n == 1 ? 0 : (k * (count - 1) + (n - 1) / 2) / (n - 1);
    if (out.empty() || out.back() != f) out.push_back(f);
  }
  return out;
}

class PageBuilder {
 public:
  PageBuilder(const fs::path& dir, const ReportOptions& o) : dir_(dir), o_(o), assets_(dir / "report") {}

  fs::path build() {
    const fs::path run_file = dir_ / "run.json";
    if (!fs::exists(run_file)) throw std::runtime_error(fmt::format("{}: no run.json: not a furrow run folder", dir_.string()));
    run_ = read_json(run_file);
    fs::create_directories(assets_);
    open_cache();
    json data;
    data["furrow"] = run_.value("furrow", json::object());
    data["graph"] = run_.value("graph", json::object());
    data["run"] = run_.value("run", json::object());
    data["variants"] = run_.value("variants", json::array());
    data["cache_repairs"] = run_.value("cache_repairs", json::array());
    data["timeline"] = run_.value("timeline", json::array());
    data["nodes"] = node_rows();
    data["metrics"] = fs::exists(dir_ / "metrics.json") ? read_json(dir_ / "metrics.json") : json::object();
    data["sweep"] = sweep_table(data["metrics"]);
    data["outputs"] = output_sections();
    data["viewer"] = copy_three();
    data["pick"] = pick_page();
    data["warnings"] = warnings_;
    write_file_atomic(assets_ / "data.js", "window.FURROW_REPORT = " + data.dump() + ";\n");
    for (const char* a : {"report.js", "viewer.js", "view_turns.js", "report.css"}) write_file_atomic(assets_ / a, report_asset(a));
    std::string page = report_asset("index.html");
    replace(page, "{{TITLE}}", html_escape(fs::path(data["graph"].value("file", std::string("run"))).filename().string() + " — " +
                                           data["run"].value("status", std::string("?"))));
    replace(page, "{{GRAPH_SVG}}", graph_html(dir_, assets_, [&](const std::string& m) { warn(m); }));
    const fs::path index = dir_ / "index.html";
    write_file_atomic(index, page);
    return index;
  }

 private:
  void warn(const std::string& m) {
    warnings_.push_back(m);
    if (o_.warn) o_.warn(m);
  }

  static void replace(std::string& s, const std::string& what, const std::string& with) {
    if (auto at = s.find(what); at != std::string::npos) s.replace(at, what.size(), with);
  }

  void open_cache() {
    std::error_code ec;
    if (!o_.cache_root.empty() && fs::is_directory(o_.cache_root / "objects", ec)) cache_.emplace(o_.cache_root);
  }

  // The nodes table: run.json's records with the outputs each one exported.
  json node_rows() {
    std::map<std::string, json> outs;
    for (auto& o : run_.value("outputs", json::array())) outs[o.value("node", "")].push_back(o.value("name", ""));
    json rows = json::array();
    for (auto& n : run_.value("nodes", json::array())) {
      json r = {{"id", n.value("id", "")}, {"type", n.value("type", "")}, {"status", n.value("status", "")},
                {"seconds", n.value("seconds", 0.0)}};
      for (const char* k : {"frames", "frames_reused", "error", "job", "host"})
        if (n.contains(k)) r[k] = n[k];
      if (auto it = outs.find(r["id"].get<std::string>()); it != outs.end()) r["outputs"] = it->second;
      rows.push_back(r);
    }
    return rows;
  }

  // For a sweep, variants x metrics: metrics.json names a value that several
  // variants give NAME@VARIANT.
  json sweep_table(const json& metrics) {
    const json variants = run_.value("variants", json::array());
    if (variants.size() < 2) return nullptr;
    std::vector<std::string> names;
    json rows = json::array();
    for (auto& v : variants) {
      const std::string label = v.value("label", "");
      json cells = json::object();
      for (auto& [k, val] : metrics.items()) {
        const auto at = k.rfind('@');
        if (at == std::string::npos || k.substr(at + 1) != label) continue;
        const std::string name = k.substr(0, at);
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
        cells[name] = val;
      }
      rows.push_back({{"label", label}, {"assignments", v.value("assignments", json::object())}, {"metrics", cells}});
    }
    return {{"metrics", names}, {"rows", rows}};
  }

  json output_sections() {
    json sections = json::array();
    for (auto& o : run_.value("outputs", json::array())) {
      if (!o.contains("files")) continue;
      json base = {{"name", o.value("name", "")}, {"node", o.value("node", "")}, {"port", o.value("port", "")}};
      if (o.contains("variant")) base["variant"] = o["variant"];
      std::map<Kind, std::vector<fs::path>> by_kind;
      for (auto& f : o["files"]) by_kind[kind_of(f.get<std::string>())].push_back(f.get<std::string>());
      const std::string id = slug(base["name"].get<std::string>() + (o.contains("variant") ? "@" + o["variant"].get<std::string>() : ""));
      if (auto it = by_kind.find(Kind::Picture); it != by_kind.end()) sections.push_back(pictures(base, id, it->second));
      if (auto it = by_kind.find(Kind::Video); it != by_kind.end())
        for (auto& f : it->second) sections.push_back(video(base, id, f));
      if (auto it = by_kind.find(Kind::Mesh); it != by_kind.end()) sections.push_back(meshes(base, id, o.value("key", ""), it->second));
      if (auto it = by_kind.find(Kind::Gltf); it != by_kind.end())
        for (auto& f : it->second) sections.push_back(gltf(base, id, f));
      if (auto it = by_kind.find(Kind::Table); it != by_kind.end())
        for (auto& f : it->second) sections.push_back(table(base, f));
    }
    return sections;
  }

  json pictures(json s, const std::string& id, const std::vector<fs::path>& files) {
    s["kind"] = "pictures";
    json items = json::array();
    for (size_t k = 0; k < files.size(); ++k) {
      const fs::path& f = files[k];
      json item = {{"file", f.generic_string()}};
      const auto frame = frame_of(f);
      if (frame) item["frame"] = *frame;
      const fs::path thumb = fs::path("report/thumbs") / id / (f.stem().string() + ".jpg");
      try {
        write_thumbnail(dir_ / f, dir_ / thumb, o_.thumbnail_width);
        item["thumb"] = thumb.generic_string();
      } catch (const std::exception& e) {
        warn(e.what());
      }
      items.push_back(item);
    }
    s["items"] = items;
    return s;
  }

  json video(json s, const std::string& id, const fs::path& f) {
    s["kind"] = "video";
    s["file"] = f.generic_string();
    if (lower_extension(f) == ".webm" || lower_extension(f) == ".mp4") {
      s["src"] = f.generic_string();
      return s;
    }
    const fs::path webm = fs::path("report/media") / (id + ".webm");
    std::string why;
    if (write_webm(dir_ / f, dir_ / webm, why)) s["src"] = webm.generic_string();
    else warn(fmt::format("video '{}' is linked, not shown inline: {}", f.generic_string(), why));
    return s;
  }

  // The viewer's frames: from the cache entry run.json names (which has the
  // properties an OBJ cannot carry), else from the exported files.
  json meshes(json s, const std::string& id, const std::string& key, std::vector<fs::path> files) {
    s["kind"] = "meshes";
    std::sort(files.begin(), files.end());
    ValuePtr value;
    if (cache_ && !key.empty()) try {
        value = cache_->load(Key::from_hex(key));
      } catch (const std::exception&) {
        value = nullptr;  // gone or damaged: the files still show the shape
      }
    const auto seq = value_cast<Sequence>(value);
    json frames = json::array();
    for (size_t k : sample_frames(files.size(), o_.mesh_frames)) {
      const fs::path& f = files[k];
      const size_t frame = frame_of(f).value_or(k);
      const std::string mesh_id = id + "_" + std::to_string(frame);
      const fs::path script = fs::path("report/meshes") / (mesh_id + ".js");
      try {
        MeshPreview p;
        std::shared_ptr<const Mesh> m = seq && frame < seq->size() ? seq->item<Mesh>(frame) : value_cast<Mesh>(value);
        p = m ? preview_of(*m) : preview_of_file(dir_ / f);
        fs::create_directories(dir_ / script.parent_path());
        write_preview_script(p, mesh_id, dir_ / script);
        frames.push_back({{"id", mesh_id}, {"frame", frame}, {"file", f.generic_string()}, {"script", script.generic_string()},
                          {"vertices", p.vertices()}, {"faces", p.faces()}, {"wrinkle", !p.wrinkle.empty()},
                          {"coarse", !p.coarse.empty()}});
      } catch (const std::exception& e) {
        warn(fmt::format("mesh '{}' is not in the viewer: {}", f.generic_string(), e.what()));
      }
    }
    s["count"] = files.size();
    s["frames"] = frames;
    return s;
  }

  // A GLB for the viewer to play with its clip (three.js's GLTFLoader and
  // AnimationMixer): its bytes in a script, as the meshes travel, since a
  // page opened from file:// may load scripts but not fetch files.
  json gltf(json s, const std::string& id, const fs::path& f) {
    s["kind"] = "gltf";
    s["file"] = f.generic_string();
    const fs::path script = fs::path("report/meshes") / (id + ".glb.js");
    try {
      const std::string bytes = read_text(dir_ / f);
      s["bytes"] = bytes.size();
      if (bytes.size() > o_.max_glb_bytes) {
        warn(fmt::format("'{}' ({} MB) is linked, not played in the viewer (over {} MB)", f.generic_string(), bytes.size() >> 20,
                         o_.max_glb_bytes >> 20));
        return s;
      }
      fs::create_directories(dir_ / script.parent_path());
      write_file_atomic(dir_ / script, fmt::format("furrowGlb({}, \"{}\");\n", json(id).dump(), base64(bytes.data(), bytes.size())));
      s["id"] = id;
      s["script"] = script.generic_string();
    } catch (const std::exception& e) {
      warn(fmt::format("'{}' is not in the viewer: {}", f.generic_string(), e.what()));
    }
    return s;
  }

  json table(json s, const fs::path& f) {
    try {
      json t = read_csv_table(dir_ / f);
      bool curve = false;
      for (auto& c : t["columns"]) curve = curve || c == "epoch";
      s["kind"] = curve ? "curves" : "table";
      s["file"] = f.generic_string();
      s["table"] = t;
    } catch (const std::exception& e) {
      warn(e.what());
      s["kind"] = "missing";
    }
    return s;
  }

  // three.js into the run folder, so the page needs nothing from outside it.
  json copy_three() {
    json v;
    v["available"] = copy_three_js(assets_ / "vendor", [&](const std::string& m) { warn(m); });
    return v;
  }

  // A run on a mesh of the user's (a transfer graph's target_mesh): the
  // page to place its landmarks by clicking, DIR/pick.html, started from
  // the landmarks the run used (target_landmarks.csv) where it wrote them.
  json pick_page() {
    for (const json& variant : run_.value("variants", json::array())) {
      const json vars = variant.value("vars", json::object());
      const std::string mesh = vars.value("target_mesh", std::string());
      if (mesh.empty() || (vars.contains("target") && vars.value("target", std::string()) != "mesh")) continue;
      std::error_code ec;
      if (!fs::exists(mesh, ec)) continue;
      PickOptions po;
      if (fs::exists(dir_ / "target_landmarks.csv", ec)) po.landmarks_file = dir_ / "target_landmarks.csv";
      po.warn = [&](const std::string& m) { warn(m); };
      try {
        write_pick_page(mesh, dir_, po);
      } catch (const std::exception& e) {
        warn(fmt::format("the landmark picking page was not written: {}", e.what()));
        return nullptr;
      }
      return json{{"page", "pick.html"}, {"mesh", mesh}, {"from_run", !po.landmarks_file.empty()}};
    }
    return nullptr;
  }

  fs::path dir_;
  const ReportOptions& o_;
  fs::path assets_;
  json run_;
  std::optional<DiskCache> cache_;
  json warnings_ = json::array();
};

}  // namespace

fs::path write_report(const fs::path& run_dir, const ReportOptions& options) {
  return PageBuilder(run_dir, options).build();
}

}  // namespace furrow::report
