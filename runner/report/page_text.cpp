#include "runner/report/page_text.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace furrow::report {

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '"' ? "&quot;" : std::string(1, c);
  return o;
}

std::string read_text(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot be read", f.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace furrow::report
