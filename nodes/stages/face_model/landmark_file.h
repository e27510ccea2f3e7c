#pragma once
// A landmark list from a file, so the list furrow wrote out (face.complete_
// landmarks' `landmarks`, exported as CSV or .npy) can be corrected by hand
// and given back: 68 vertex indices, -1 where there is none. A text file
// holds them separated by commas, spaces or newlines (brackets and `#`
// comments are allowed, so a YAML list pasted into a file reads too); a .npy
// holds a float vector.
//
//   std::vector<double> marks = read_landmark_file("X/target_landmarks.csv");
#include <filesystem>
#include <vector>

namespace furrow {

// Throws std::invalid_argument naming the file and line of anything that is
// not a number.
std::vector<double> read_landmark_file(const std::filesystem::path& path);

}  // namespace furrow
