#pragma once
// FFmpeg's complaints while a video decodes, counted. OpenCV reads videos
// through FFmpeg and keeps its log to stderr: a packet the decoder could not
// decode is patched over (concealed) and still arrives as a frame, so the
// frame count alone misses it, and the complaints land in the terminal
// without the file's name. While a DecoderLog lives, FFmpeg's messages at
// error level go to it instead: counted, the first kept with the frame it
// came at. FFmpeg has one log per process, so one video is counted at a
// time (a second DecoderLog waits for the first).
//
//   DecoderLog log;
//   while (cap.read(frame)) log.at_frame(++i);   // the frame decoding next
//   log.errors(); log.first_frame(); log.first_message();
//
// libavutil (Debian's libavutil-dev, which OpenCV's video I/O links too).
#include <string>

namespace furrow {

class DecoderLog {
 public:
  DecoderLog();
  ~DecoderLog();
  DecoderLog(const DecoderLog&) = delete;
  DecoderLog& operator=(const DecoderLog&) = delete;

  void at_frame(int frame);     // errors from now on are this frame's
  int errors() const;           // messages at error level or worse so far
  int first_frame() const;      // the frame of the first; -1: none
  std::string first_message() const;
};

}  // namespace furrow
