#pragma once
// Base64 (RFC 4648, with padding): how a mesh's float arrays travel inside
// the viewer's script files.
#include <cstddef>
#include <string>

namespace furrow::report {

std::string base64(const void* data, size_t bytes);

}  // namespace furrow::report
