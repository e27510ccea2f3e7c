#include "nodes/stages/capture/decoder_log.h"

#include <cstdarg>
#include <cstdio>
#include <mutex>

extern "C" {
#include <libavutil/log.h>
}

namespace furrow {
namespace {

// One video at a time holds FFmpeg's log.
std::mutex& holder() {
  static std::mutex m;
  return m;
}

// What the current holder has seen. FFmpeg may log from its decoding
// threads, so the state has its own lock.
struct Seen {
  std::mutex lock;
  int frame = 0, errors = 0, first_frame = -1;
  std::string first;
};
Seen& seen() {
  static Seen s;
  return s;
}

void on_log(void*, int level, const char* format, va_list args) {
  if (level > AV_LOG_ERROR) return;  // warnings and chatter: OpenCV's level drops them too
  char text[512];
  va_list copy;
  va_copy(copy, args);
  std::vsnprintf(text, sizeof text, format, copy);
  va_end(copy);
  Seen& s = seen();
  std::lock_guard<std::mutex> g(s.lock);
  if (s.errors++ == 0) {
    s.first_frame = s.frame;
    s.first = text;
    while (!s.first.empty() && (s.first.back() == '\n' || s.first.back() == ' ')) s.first.pop_back();
  }
}

}  // namespace

DecoderLog::DecoderLog() {
  holder().lock();
  Seen& s = seen();
  {
    std::lock_guard<std::mutex> g(s.lock);
    s.frame = 0, s.errors = 0, s.first_frame = -1, s.first.clear();
  }
  av_log_set_callback(on_log);
}

DecoderLog::~DecoderLog() {
  av_log_set_callback(av_log_default_callback);
  holder().unlock();
}

void DecoderLog::at_frame(int frame) {
  std::lock_guard<std::mutex> g(seen().lock);
  seen().frame = frame;
}

int DecoderLog::errors() const {
  std::lock_guard<std::mutex> g(seen().lock);
  return seen().errors;
}

int DecoderLog::first_frame() const {
  std::lock_guard<std::mutex> g(seen().lock);
  return seen().first_frame;
}

std::string DecoderLog::first_message() const {
  std::lock_guard<std::mutex> g(seen().lock);
  return seen().first;
}

}  // namespace furrow
