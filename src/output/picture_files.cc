// Whole-file checks for what child processes write (gnuplot and ffmpeg do not always report a failed
// write) and the PNG writer for rendered frames (libpng).
#include "output/picture_files.h"

#include <png.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <stdexcept>

namespace hummingbird {
namespace fs = std::filesystem;

namespace {
// libpng reports errors through this instead of printing them: the caller names the file.
extern "C" void png_quiet_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
extern "C" void png_quiet_warning(png_structp, png_const_charp) {}
}  // namespace

void write_png(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wbe");
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_quiet_error, png_quiet_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  auto fail = [&](int err) {
    std::fclose(f);
    std::remove(path.c_str());  // No half-written frame is left behind.
    const std::string full = disk_full_cause(path);
    throw std::runtime_error("cannot write '" + path + "': " +
                             (err             ? std::strerror(err)
                              : !full.empty() ? full
                                              : "libpng failed"));
  };
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    const int err = errno;
    png_destroy_write_struct(&png, &info);
    fail(err);
  }
  errno = 0;
  png_init_io(png, f);
  png_set_compression_level(png, 1);  // Speed over size: frames are intermediate output.
  // No filter: for these flat-coloured frames both the fastest and the smallest (frame 15 of the
  // hover flight: 8.2 ms and 74 KB, against 11.4 ms and 78 KB with the Sub filter).
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  errno = 0;
  const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
  const int err = errno;
  if (!flushed) fail(err);
  if (std::fclose(f) != 0) {
    const int e = errno;
    std::remove(path.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(e));
  }
}

bool png_complete(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  char head[8], tail[12];
  if (!in.read(head, 8) || std::memcmp(head, kSignature, 8) != 0) return false;
  in.seekg(-12, std::ios::end);
  // The last chunk is IEND: length 0, type "IEND", its CRC.
  return in.read(tail, 12) && std::memcmp(tail, "\0\0\0\0IEND", 8) == 0;
}

bool pdf_complete(const std::string& path) {
  // A PDF starts with "%PDF-" and its trailer ends with "%%EOF" (and maybe an end of line): a file
  // cut short by a full disk has no trailer.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 16) return false;
  char head[5], tail[8];
  in.seekg(0);
  if (!in.read(head, 5) || std::memcmp(head, "%PDF-", 5) != 0) return false;
  in.seekg(size - 8);
  if (!in.read(tail, 8)) return false;
  const std::string t(tail, 8);
  return t.find("%%EOF") != std::string::npos;
}

bool picture_complete(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".pdf" ? pdf_complete(path) : png_complete(path);
}

bool mp4_complete(const std::string& path) {
  // Top-level boxes (32-bit big-endian size, 4-character type) must tile the file exactly, and one
  // of them is the movie header 'moov' (written last by ffmpeg, so a cut file has none).
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  std::streamoff at = 0;
  bool moov = false;
  for (int boxes = 0; at < size && boxes < 10000; ++boxes) {
    unsigned char h[16];
    in.seekg(at);
    if (!in.read(reinterpret_cast<char*>(h), 8)) return false;
    uint64_t box = (uint64_t(h[0]) << 24) | (uint64_t(h[1]) << 16) | (uint64_t(h[2]) << 8) | h[3];
    if (box == 1) {  // A 64-bit size follows the type.
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {
      box = static_cast<uint64_t>(size - at);  // To the end of the file.
    }
    if (box < 8 || box > static_cast<uint64_t>(size - at)) return false;
    if (std::memcmp(h + 4, "moov", 4) == 0) moov = true;
    at += static_cast<std::streamoff>(box);
  }
  return moov && at == size;
}

std::string disk_full_cause(const std::string& path) {
  struct statvfs v;
  const std::string dir = fs::path(path).parent_path().string();
  if (::statvfs(dir.empty() ? "." : dir.c_str(), &v) == 0 && v.f_bavail * v.f_frsize < 64 * 1024)
    return std::strerror(ENOSPC);
  return "";
}

}  // namespace hummingbird
