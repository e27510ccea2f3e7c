#pragma once
// Registers every built-in node type into the registry. Call once at start-up
// (the runner and the tests do).
#include <filesystem>
#include <string>

namespace furrow {
class Registry;
void register_builtin_nodes(Registry& r);
// Registry::global() with built-in nodes registered (idempotent).
Registry& builtin_registry();
// A video file re-encoded as VP8 WebM, for browsers (the run page): the
// video module's work, loaded by the first call, so that only a run with
// videos loads OpenCV's video I/O. false, with `why`, when the video cannot
// be read or VP8 cannot be written.
bool transcode_video_to_webm(const std::filesystem::path& video, const std::filesystem::path& webm, std::string& why);
}  // namespace furrow
