#pragma once
// What an outputs: entry's `picture:` turns into: the node types that draw a
// value of some type as one picture, chosen from the registered picture
// makers (Registry::add_picture_maker). A seq<mesh>: render.mesh per frame,
// then image.row; a mesh: render.mesh; a seq<image>: image.row.
#include <string>
#include <vector>

namespace furrow {

struct NodeType;

struct PictureStep {
  const NodeType* type = nullptr;
  std::string value_port;  // the input the value (or the step before's picture) feeds
  std::string out_port;    // the output the next step (or the entry) takes
  bool per_frame = false;  // runs once per frame of a sequence (foreach value_port)
};

// The steps from a value of `type` to a picture, in order; empty, with `why`
// set, where no registered maker draws it.
std::vector<PictureStep> picture_chain(const std::string& type, std::string& why);

}  // namespace furrow
