#include "graph/run/dot_views.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace furrow {

namespace {

// The include prefixes a node id lies in: "a/b/c" -> "a/", "a/b/".
std::vector<std::string> prefixes_of(const std::string& id) {
  std::vector<std::string> out;
  for (size_t slash = id.find('/'); slash != std::string::npos; slash = id.find('/', slash + 1)) out.push_back(id.substr(0, slash + 1));
  return out;
}

// What stands for node `id` in the drawing of `view`: the node itself when
// it lies directly in the view, else the box one level below the deepest
// prefix the two share ("stills/learn/" for stills/learn/data/model seen
// from stills/target/), or the node where nothing is below.
std::string stand_in(const std::string& id, const std::string& view) {
  size_t common = 0;  // length of the shared prefix, ending at a '/'
  for (size_t i = 0; i < std::min(id.size(), view.size()) && id[i] == view[i]; ++i)
    if (id[i] == '/') common = i + 1;
  const size_t next = id.find('/', common);
  return next == std::string::npos ? id : id.substr(0, next + 1);
}

// How a box of many nodes is filled: the most telling of its nodes' fills
// (a failure, then work done, then skipped, then cached).
std::string worst_fill(const std::vector<std::string>& fills) {
  for (const char* f : {"#f28b82", "#f8c27a", "#d5d5d5", "#b7e4a7"})
    if (std::count(fills.begin(), fills.end(), f)) return f;
  return fills.empty() ? "#ffffff" : fills.front();
}

// A node that only makes a picture (or a strip or video of them): most of
// a graph's nodes, which would bury the stages in a drawing.
bool is_picture(const PlanNode& n) {
  const std::string& t = n.def->type_name;
  return t.rfind("render.", 0) == 0 || t.rfind("image.", 0) == 0 || t == "video.encode";
}

// A drawing of more than this many boxes names the ports of an edge in its
// tooltip instead of a label: the labels widen every rank of a left-to-right
// layout (the demo's overview, 47 boxes: 3,719 pt wide with them, 2,340
// without and with the tighter spacing below), and the drawing is read at
// a scale where they could not be.
constexpr size_t kLabelledEdgesUpTo = 20;
const char* const kDenseLayout = "  ranksep=0.3;\n  nodesep=0.15;\n";

// The pictures of a view, drawn apart when there are this many or more.
constexpr size_t kPicturesApart = 3;
const char* const kPictures = "~pictures";

// Nodes directly in `view` (not in one of its includes) that make pictures.
size_t pictures_in(const Plan& plan, const std::string& view) {
  size_t n = 0;
  for (auto& pn : plan.nodes) n += pn.id.rfind(view, 0) == 0 && stand_in(pn.id, view) == pn.id && is_picture(pn);
  return n;
}

// `pictures`: the drawing of the view's pictures alone (with the nodes
// that feed them as stand-ins); otherwise the view with its pictures one box.
std::string view_dot(const Plan& plan, const std::vector<DotStyle>& styles, const std::string& view, bool pictures) {
  std::map<std::string, std::vector<size_t>> boxes;  // include box (or the pictures) -> its nodes
  std::set<std::string> outside;                      // stand-ins of nodes outside the view that feed it
  std::set<std::pair<std::string, std::string>> group_edges;
  std::string nodes, edges;
  std::vector<std::pair<std::string, std::string>> port_edges;  // (from -> to, "port -> port")
  const bool pictures_apart = !pictures && pictures_in(plan, view) >= kPicturesApart;
  const auto inside = [&](const PlanNode& n) {
    return n.id.rfind(view, 0) == 0 && (!pictures || (stand_in(n.id, view) == n.id && is_picture(n)));
  };
  // What stands for a node inside the drawing: itself, its include's box, or the pictures' box.
  const auto drawn_as = [&](const PlanNode& n) {
    const std::string s = stand_in(n.id, view);
    return s == n.id && pictures_apart && is_picture(n) ? view + kPictures : s;
  };
  for (size_t i = 0; i < plan.nodes.size(); ++i) {
    const auto& n = plan.nodes[i];
    if (!inside(n)) continue;
    const std::string me = drawn_as(n);
    if (me != n.id) {
      boxes[me].push_back(i);
    } else {
      const std::string label = n.id.substr(view.size()) + "\n" + n.def->type_name + (n.foreach() ? " (foreach)" : "");
      nodes += fmt::format("  {} [label={}, fillcolor={}, tooltip={}{}];\n", dot_quoted(n.id), dot_quoted(label), dot_quoted(styles[i].fill),
                           dot_quoted(styles[i].tooltip), styles[i].url.empty() ? "" : ", URL=" + dot_quoted(styles[i].url));
    }
    for (auto& [port, in] : n.inputs) {
      const PlanNode& source = plan.nodes[in.node];
      const std::string& from_id = source.id;
      const bool source_inside = inside(source);
      const std::string from = source_inside ? drawn_as(source) : stand_in(from_id, view);
      if (!source_inside) outside.insert(from);
      if (from == from_id && me == n.id)
        port_edges.emplace_back(dot_quoted(from) + " -> " + dot_quoted(me), dot_quoted(in.port + " -> " + port));
      else if (from != me) group_edges.insert({from, me});
    }
  }
  for (auto& [box, members] : boxes) {
    std::vector<std::string> fills;
    for (size_t i : members) fills.push_back(styles[i].fill);
    const bool is_pictures = box == view + kPictures;
    const std::string label = is_pictures ? fmt::format("{} pictures", members.size())
                                          : fmt::format("{}\n{} nodes", box.substr(view.size()), members.size());
    const std::string tip = is_pictures ? fmt::format("{} nodes that make pictures", members.size())
                                        : fmt::format("include {}: {} nodes", box, members.size());
    nodes += fmt::format("  {} [label={}, shape={}, fillcolor={}, tooltip={}, URL={}];\n", dot_quoted(box), dot_quoted(label),
                         is_pictures ? "folder" : "box3d", dot_quoted(worst_fill(fills)), dot_quoted(tip), dot_quoted("#graph-" + box));
  }
  for (const std::string& o : outside)
    nodes += fmt::format("  {} [label={}, style=\"rounded,dashed\", fillcolor=\"#ffffff\"{}];\n", dot_quoted(o), dot_quoted(o),
                         o.back() == '/' ? ", URL=" + dot_quoted("#graph-" + o) : std::string());
  const size_t drawn = std::count(nodes.begin(), nodes.end(), '\n');
  const bool dense = drawn > kLabelledEdgesUpTo;
  for (auto& [edge, ports] : port_edges) edges += fmt::format("  {} [{}={}];\n", edge, dense ? "tooltip" : "label", ports);
  for (auto& [a, b] : group_edges) edges += fmt::format("  {} -> {};\n", dot_quoted(a), dot_quoted(b));
  return kDotPreamble + std::string(dense ? kDenseLayout : "") + nodes + edges + "}\n";
}

}  // namespace

std::map<std::string, std::string> include_views(const Plan& plan, const std::vector<DotStyle>& styles) {
  std::set<std::string> views{""};
  for (auto& n : plan.nodes)
    for (auto& p : prefixes_of(n.id)) views.insert(p);
  std::map<std::string, std::string> out;
  for (const std::string& v : views) {
    out[v] = view_dot(plan, styles, v, false);
    if (pictures_in(plan, v) >= kPicturesApart) out[v + kPictures] = view_dot(plan, styles, v, true);
  }
  return out;
}

}  // namespace furrow
