#include "base/io/stale_view.h"

#include <cerrno>
#include <system_error>
#include <thread>

namespace furrow {

bool StaleView::wait() {
  const auto now = std::chrono::steady_clock::now();
  if (!started_) since_ = now, started_ = true;
  if (now - since_ >= kStaleViewFor) return false;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return true;
}

void make_folders(const std::filesystem::path& folder) {
  StaleView view;
  for (;;) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (!ec) return;
    if (ec != std::errc::no_such_file_or_directory || !view.wait())
      throw std::filesystem::filesystem_error("cannot create directories", folder, ec);
  }
}

}  // namespace furrow
