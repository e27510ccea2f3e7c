#include "nodes/adapters/builtin_module.h"

#include <fmt/format.h>

#include <OpenMesh/Core/System/config.h>
#include <opencv2/core/version.hpp>

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#include "graph/api/plugin.h"
#include "graph/api/registry.h"
#include "nodes/values/value_types.h"
#include "nodes/values/video.h"

namespace furrow {

// The geometry and image libraries the stages use (the engine uses neither).
FURROW_LIBRARY_VERSION("OpenMesh", fmt::format("{}.{}", OM_VERSION >> 16, (OM_VERSION >> 8) & 0xff));
FURROW_LIBRARY_VERSION("OpenCV", CV_VERSION);  // core and imgproc here; video I/O in the video module

namespace {

// Built-in modules live beside this library: <lib>/furrow/modules/NAME.so.
std::filesystem::path module_file(const std::string& name) {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&register_builtin_nodes), &info) == 0 || !info.dli_fname)
    throw std::runtime_error("cannot tell where libfurrow_nodes.so is, to find the " + name + " module");
  return std::filesystem::path(info.dli_fname).parent_path() / "furrow" / "modules" / (name + ".so");
}

}  // namespace

void register_builtin_nodes(Registry& r) {
  register_domain_value_types(r);
  register_this_module(r);
  // OpenCV's video I/O (nodes/modules/video/video_module.cpp).
  r.add_lazy_module("video", {"capture.ingest", "capture.synthesize", "video.encode"}, {},
                    [] { load_plugin(module_file("video"), "builtin"); });
#ifdef FURROW_LEARNING_MODULE
  // libtorch's stages, loaded when a graph (or a cache entry) names one of
  // these; nodes/modules/learning/learning_module.cpp is that module.
  r.add_lazy_module("learning",
                    {"eval.wrinkles", "vae.decode", "vae.encode", "vae.train", "wen.interpolate", "wen.predict", "wen.sample",
                     "wen.train"},
                    {"vae_model", "wen_model"}, [] { load_plugin(module_file("learning"), "builtin"); });
#endif
}

Registry& builtin_registry() {
  static Registry& r = [] () -> Registry& {
    auto& g = Registry::global();
    register_builtin_nodes(g);
    return g;
  }();
  return r;
}

bool transcode_video_to_webm(const std::filesystem::path& video, const std::filesystem::path& webm, std::string& why) {
  if (!installed_webm_transcoder()) builtin_registry().load_module("video");
  const WebmTranscoder transcoder = installed_webm_transcoder();
  if (!transcoder) throw std::runtime_error("the video module loaded but installed no WebM transcoder");
  return transcoder(video, webm, why);
}

}  // namespace furrow
