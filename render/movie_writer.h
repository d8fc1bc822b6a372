// A video file written frame by frame through FFmpeg's libraries (libavformat for the container,
// libavcodec for the encoder, libswscale for RGB → YUV 4:2:0): H.264 where the encoder is there
// (libx264), MPEG-4 Part 2 otherwise. Frames are encoded as they come, so a movie of any length
// needs the memory of one frame and writes no PNGs.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "render/image.h"

namespace perigran::render {

// Whether this build can write movies (FFmpeg's development files found at configure time).
bool movies_available();

// Throws InputError, before anything is drawn, when FFmpeg knows no container for the name's
// extension or the container cannot hold the encoder's video (a .gif, for one, holds no H.264).
void check_movie_name(const std::filesystem::path& path);

class MovieWriter {
public:
  // Throws InputError for a size the encoder cannot take (odd width or height) or a bad fps, and
  // std::runtime_error naming the path when the file or the encoder cannot be opened.
  MovieWriter(const std::filesystem::path& path, int width, int height, int fps);
  ~MovieWriter();
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  void write(const Image& frame); // frame must be width × height
  void close();                   // flushes the encoder and writes the trailer
  const std::string& codec() const { return codec_; }
  int frames() const { return frames_; }

private:
  struct State;
  std::unique_ptr<State> state_;
  std::string codec_;
  int frames_ = 0;
};

} // namespace perigran::render
