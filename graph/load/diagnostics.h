#pragma once
// Source locations and error collection: every problem in a graph file is
// reported at once, each naming file:line:column and the node/port.
#include <string>
#include <vector>

namespace furrow {

struct SourceLoc {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0 = unknown
  std::string str() const;
};

struct Diagnostic {
  SourceLoc loc;
  std::string message;
};

class Diagnostics {
 public:
  void error(const SourceLoc& loc, std::string message) { items_.push_back({loc, std::move(message)}); }
  bool ok() const { return items_.empty(); }
  const std::vector<Diagnostic>& items() const { return items_; }
  std::string format() const;  // one "file:line:col: error: message" per line

 private:
  std::vector<Diagnostic> items_;
};

// Thrown when a graph cannot be loaded; carries every diagnostic found.
struct GraphError : std::exception {
  Diagnostics diags;
  std::string text;
  explicit GraphError(Diagnostics d) : diags(std::move(d)), text(diags.format()) {}
  const char* what() const noexcept override { return text.c_str(); }
};

// " (did you mean 'x'?)" for the closest candidate, or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace furrow
