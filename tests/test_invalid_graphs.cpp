// The invalid-graph corpus (tests/data/invalid_graphs, see its README): each
// graph is refused by `furrow validate` and by `furrow run` with exit 2 and
// an error at the file:line expected.txt names, and a refused run computes
// nothing (no cache entry, no run folder).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "run_furrow.h"
#include "test_support.h"

namespace fs = std::filesystem;
using furrow::test::sh;
using furrow::test::TempDir;

namespace {

struct Case {
  std::string file, at, message;  // at: "NNN_x.yaml:3" or "lib/ok.yaml:5"
};

const fs::path kCorpus = fs::path(FURROW_SOURCE_DIR) / "tests" / "data" / "invalid_graphs";

std::vector<Case> corpus() {
  std::vector<Case> out;
  std::ifstream in(kCorpus / "expected.txt");
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    Case c;
    std::getline(ss, c.file, '\t');
    std::getline(ss, c.at, '\t');
    std::getline(ss, c.message);
    for (size_t p; (p = c.message.find("{dir}")) != std::string::npos;) c.message.replace(p, 5, kCorpus.string());
    out.push_back(c);
  }
  return out;
}

// The first error line names the case's file:line (as a path ending in it)
// and says what the corpus expects.
void expect_refusal(const Case& c, const furrow::test::Result& r) {
  EXPECT_EQ(r.code, 2) << c.file << "\n" << r.out;
  EXPECT_NE(r.out.find("/" + c.at + ":"), std::string::npos) << c.file << ": expected an error at " << c.at << "\n" << r.out;
  EXPECT_NE(r.out.find(c.message), std::string::npos) << c.file << ": expected '" << c.message << "'\n" << r.out;
}

}  // namespace

TEST(InvalidGraphs, TheCorpusHasOverAHundredCasesEachOnDisk) {
  const auto cases = corpus();
  EXPECT_GE(cases.size(), 100u);
  size_t files = 0;
  for (auto& e : fs::directory_iterator(kCorpus)) files += e.path().extension() == ".yaml";
  EXPECT_EQ(files, cases.size()) << "every graph in the corpus has its line in expected.txt";
}

TEST(InvalidGraphs, ValidateRefusesEachAtItsFileAndLine) {
  TempDir d;
  for (const Case& c : corpus()) expect_refusal(c, sh("validate '" + (kCorpus / c.file).string() + "'", d.path));
}

TEST(InvalidGraphs, RunRefusesEachAndComputesNothing) {
  TempDir d;
  for (const Case& c : corpus()) {
    expect_refusal(c, sh("run '" + (kCorpus / c.file).string() + "' --cache c --out o -q", d.path));
    EXPECT_FALSE(fs::exists(d.path / "o")) << c.file << ": a refused run wrote its run folder";
    if (fs::exists(d.path / "c" / "objects")) {
      for (auto& e : fs::recursive_directory_iterator(d.path / "c" / "objects")) {
        EXPECT_FALSE(e.is_regular_file()) << c.file << ": a refused run stored " << e.path();
      }
    }
  }
}
