#include "render/movie_writer.h"

#include "render/input_error.h"

#include <stdexcept>

#ifdef PERIGRAN_HAVE_MOVIES
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}
#endif

namespace perigran::render {

#ifdef PERIGRAN_HAVE_MOVIES

bool movies_available() {
  return true;
}

namespace {
const AVCodec* movie_encoder() {
  const AVCodec* encoder = avcodec_find_encoder(AV_CODEC_ID_H264);
  return encoder ? encoder : avcodec_find_encoder(AV_CODEC_ID_MPEG4);
}
} // namespace

void check_movie_name(const std::filesystem::path& path) {
  const AVOutputFormat* container = av_guess_format(nullptr, path.c_str(), nullptr);
  const std::string extension = path.extension().string();
  if (!container)
    throw InputError("--movie " + path.string() + ": FFmpeg knows no container for " +
                     (extension.empty() ? std::string("a name without an extension")
                                        : "the extension " + extension) +
                     " (expected .mp4, .mkv or .avi)");
  const AVCodec* encoder = movie_encoder();
  if (encoder && avformat_query_codec(container, encoder->id, FF_COMPLIANCE_NORMAL) != 1)
    throw InputError("--movie " + path.string() + ": the " + container->name +
                     " container cannot hold " + encoder->name +
                     " video, which perigran writes (expected .mp4, .mkv or .avi)");
}

struct MovieWriter::State {
  std::filesystem::path path;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  bool open = false;

  void fail(const std::string& what, int code = 0) const {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    if (code < 0) av_strerror(code, text, sizeof text);
    throw std::runtime_error(path.string() + ": " + what +
                             (code < 0 ? std::string(": ") + text : ""));
  }
  // Sends one frame (nullptr: end of stream) and writes every packet the encoder has ready.
  void encode(const AVFrame* f) {
    int status = avcodec_send_frame(codec, f);
    if (status < 0) fail("encoding a frame", status);
    while ((status = avcodec_receive_packet(codec, packet)) == 0) {
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      status = av_interleaved_write_frame(format, packet);
      if (status < 0) fail("writing a packet", status);
    }
    if (status != AVERROR(EAGAIN) && status != AVERROR_EOF) fail("encoding", status);
  }
  ~State() {
    sws_freeContext(scale);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

MovieWriter::MovieWriter(const std::filesystem::path& path, int width, int height, int fps)
    : state_(std::make_unique<State>()) {
  if (width % 2 || height % 2)
    throw InputError("--size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": a movie needs an even width and height (YUV 4:2:0)");
  if (fps < 1 || fps > 240)
    throw InputError("--fps " + std::to_string(fps) + ": expected 1 ... 240");
  State& s = *state_;
  s.path = path;
  av_log_set_level(AV_LOG_ERROR);
  check_movie_name(path);
  int status = avformat_alloc_output_context2(&s.format, nullptr, nullptr, path.c_str());
  if (status < 0 || !s.format)
    throw InputError("--movie " + path.string() +
                     ": FFmpeg knows no container for this name (use .mp4, .mkv or .avi)");
  const AVCodec* encoder = movie_encoder();
  if (!encoder) s.fail("neither an H.264 nor an MPEG-4 encoder in this FFmpeg");
  codec_ = encoder->name;
  s.stream = avformat_new_stream(s.format, nullptr);
  s.codec = avcodec_alloc_context3(encoder);
  if (!s.stream || !s.codec) s.fail("out of memory");
  s.codec->width = width;
  s.codec->height = height;
  s.codec->time_base = AVRational{1, fps};
  s.codec->framerate = AVRational{fps, 1};
  s.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  s.codec->gop_size = 2 * fps;
  s.codec->thread_count = 1; // one core, and the same bytes from the same frames
  if (encoder->id == AV_CODEC_ID_H264) {
    av_opt_set(s.codec->priv_data, "preset", "veryfast", 0);
    av_opt_set(s.codec->priv_data, "crf", "20", 0);
  } else {
    s.codec->flags |= AV_CODEC_FLAG_QSCALE;
    s.codec->global_quality = FF_QP2LAMBDA * 3;
  }
  if (s.format->oformat->flags & AVFMT_GLOBALHEADER) s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if ((status = avcodec_open2(s.codec, encoder, nullptr)) < 0)
    s.fail(std::string("opening the ") + encoder->name + " encoder", status);
  if ((status = avcodec_parameters_from_context(s.stream->codecpar, s.codec)) < 0)
    s.fail("setting the stream's parameters", status);
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = s.codec->framerate;
  if ((status = avio_open(&s.format->pb, path.c_str(), AVIO_FLAG_WRITE)) < 0)
    s.fail("cannot create the file", status);
  if ((status = avformat_write_header(s.format, nullptr)) < 0) s.fail("writing the header", status);
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (!s.frame || !s.packet) s.fail("out of memory");
  s.frame->format = AV_PIX_FMT_YUV420P;
  s.frame->width = width;
  s.frame->height = height;
  if ((status = av_frame_get_buffer(s.frame, 0)) < 0) s.fail("allocating a frame", status);
  s.scale = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                           SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (!s.scale) s.fail("setting up RGB to YUV conversion");
  s.open = true;
}

MovieWriter::~MovieWriter() {
  try {
    close();
  } catch (...) {
    // close() was the caller's chance to hear about it
  }
}

void MovieWriter::write(const Image& image) {
  State& s = *state_;
  if (!s.open) throw std::logic_error("MovieWriter::write after close");
  if (image.width != s.codec->width || image.height != s.codec->height)
    s.fail("a frame of another size (" + std::to_string(image.width) + "x" +
           std::to_string(image.height) + ")");
  int status = av_frame_make_writable(s.frame);
  if (status < 0) s.fail("making a frame writable", status);
  const std::uint8_t* source[1] = {image.pixels.data()};
  const int stride[1] = {3 * image.width};
  sws_scale(s.scale, source, stride, 0, image.height, s.frame->data, s.frame->linesize);
  s.frame->pts = frames_++;
  s.encode(s.frame);
}

void MovieWriter::close() {
  State& s = *state_;
  if (!s.open) return;
  s.open = false;
  s.encode(nullptr);
  const int status = av_write_trailer(s.format);
  if (status < 0) s.fail("writing the trailer", status);
  avio_closep(&s.format->pb);
}

#else

bool movies_available() {
  return false;
}
void check_movie_name(const std::filesystem::path& path) {
  throw InputError("--movie " + path.string() +
                   ": this perigran was built without FFmpeg's libraries (Debian: libavcodec-dev "
                   "libavformat-dev libswscale-dev)");
}
struct MovieWriter::State {};
MovieWriter::MovieWriter(const std::filesystem::path& path, int, int, int) {
  check_movie_name(path);
}
MovieWriter::~MovieWriter() = default;
void MovieWriter::write(const Image&) {}
void MovieWriter::close() {}

#endif

} // namespace perigran::render
