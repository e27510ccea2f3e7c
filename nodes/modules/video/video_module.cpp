// The stages that write or decode video files as a module of their own
// (lib/furrow/modules/video.so): OpenCV's video I/O loads only when a graph
// names capture.synthesize, capture.ingest or video.encode, or the run page
// re-encodes a video (nodes/adapters/builtin_module.cpp declares which).
#include <opencv2/core/version.hpp>

#include "graph/api/plugin.h"
#include "nodes/values/video.h"
#include "nodes/stages/video/webm_transcode.h"

FURROW_PLUGIN("video", "video files on OpenCV's video I/O: synthetic captures, capture ingest, video.encode, WebM for the run page")

namespace {
// Runs when the module loads: the run page's WebM re-encoding is ours.
const bool kTranscoderInstalled = (furrow::install_webm_transcoder(&furrow::transcode_to_webm), true);
}  // namespace
