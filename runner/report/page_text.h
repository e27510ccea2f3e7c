#pragma once
// Text helpers every page Furrow writes shares (the run page, its graph
// drawings, furrow diff's page).
#include <filesystem>
#include <string>

namespace furrow::report {

// `s` safe inside HTML text and attribute values (< > & ").
std::string html_escape(const std::string& s);

// A whole file as bytes; throws std::runtime_error naming a file that cannot be read.
std::string read_text(const std::filesystem::path& f);

}  // namespace furrow::report
