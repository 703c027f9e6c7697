// Pictures and movies as files: whether what gnuplot or ffmpeg left is whole (they do not always
// report a failed write), and the PNG writer for rendered frames.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hummingbird {

// Whether a PNG file is whole (signature and a final IEND chunk), and whether an MP4 file is (its
// top-level boxes tile it and one is 'moov').
bool png_complete(const std::string& path);
// Whether a PDF is whole: "%PDF-" first and "%%EOF" in its last bytes.
bool pdf_complete(const std::string& path);
// png_complete or pdf_complete, by the file's extension.
bool picture_complete(const std::string& path);
bool mp4_complete(const std::string& path);
// Writes RGB pixels (rows top to bottom) as a PNG, fast compression; a failed write leaves no file.
// Throws std::runtime_error naming the file and the cause.
void write_png(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height);
// "no space left on the device" when the disk holding path is full, else "".
std::string disk_full_cause(const std::string& path);

}  // namespace hummingbird
