#pragma once
// How an output's `picture:` draws a value (graphs/README.md, "Pictures"): a
// node type that takes one value of `value_type` (or, `whole_sequence`, a
// sequence of them) at its first input that accepts it and gives a picture
// at its first output. A sequence of values with a per-value maker is drawn
// by that maker per frame, then by the sequence maker of what it made:
//
//   FURROW_PICTURE_MAKER(Mesh::kType, "render.mesh", false);   // a mesh: rendered
//   FURROW_PICTURE_MAKER(Image::kType, "image.row", true);     // images: one row
#include <string>

#include "graph/api/registry.h"

namespace furrow {

struct PictureMaker {
  std::string value_type;
  std::string node_type;
  bool whole_sequence = false;
};

// Throws on a second maker for the same value type and kind.
void add_picture_maker(PictureMaker m);
// The maker for one value of this type (or a whole sequence of them); null if none.
const PictureMaker* find_picture_maker(const std::string& value_type, bool whole_sequence);

}  // namespace furrow

#define FURROW_PICTURE_MAKER(value_type, node_type, whole_sequence)                                 \
  static const bool FURROW_CONCAT(furrow_registered_picture_, __LINE__) =                           \
      (::furrow::module_registrations().fns.push_back(                                              \
           [](::furrow::Registry&) { ::furrow::add_picture_maker({value_type, node_type, whole_sequence}); }), \
       true)
