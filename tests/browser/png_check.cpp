// png_check: decides whether a browser screenshot shows a drawing rather than a blank page.
// Decodes 8-bit PNGs (grey, grey+alpha, RGB, RGBA; non-interlaced, as Chromium writes them) with
// zlib and checks, against thresholds given on the command line:
//   - the size (when --width/--height are given),
//   - the share of pixels that differ from the most common colour (the background),
//   - the number of distinct colours (a plot has lines, text and fills of several colours).
// Exit 0 = looks like a plot, 1 = blank or too plain, 2 = usage or unreadable file.
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

namespace {

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
}

struct Image {
  std::uint32_t w = 0, h = 0;
  int channels = 0;                 // 1, 2, 3 or 4
  std::vector<unsigned char> px;    // w * h * channels, filters undone
};

int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
}

bool decode(const std::string& path, Image& img, std::string& err) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return err = "cannot open " + path, false;
  std::vector<unsigned char> d((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (d.size() < 8 || std::memcmp(d.data(), sig, 8) != 0) return err = "not a PNG", false;
  std::vector<unsigned char> idat;
  int depth = 0, ctype = -1, interlace = 0;
  for (std::size_t pos = 8; pos + 12 <= d.size();) {
    const std::uint32_t len = be32(&d[pos]);
    if (pos + 12 + len > d.size()) return err = "truncated chunk", false;
    const std::string type(reinterpret_cast<const char*>(&d[pos + 4]), 4);
    const unsigned char* body = &d[pos + 8];
    if (type == "IHDR" && len >= 13) {
      img.w = be32(body);
      img.h = be32(body + 4);
      depth = body[8];
      ctype = body[9];
      interlace = body[12];
    } else if (type == "IDAT") {
      idat.insert(idat.end(), body, body + len);
    } else if (type == "IEND") {
      break;
    }
    pos += 12 + len;
  }
  if (depth != 8 || interlace != 0) return err = "only 8-bit non-interlaced PNGs are supported", false;
  switch (ctype) {
    case 0: img.channels = 1; break;
    case 4: img.channels = 2; break;
    case 2: img.channels = 3; break;
    case 6: img.channels = 4; break;
    default: return err = "unsupported colour type " + std::to_string(ctype), false;
  }
  const std::size_t stride = std::size_t(img.w) * img.channels;
  std::vector<unsigned char> raw((stride + 1) * img.h);
  uLongf raw_len = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &raw_len, idat.data(), static_cast<uLong>(idat.size())) != Z_OK || raw_len != raw.size())
    return err = "zlib: cannot inflate image data", false;
  img.px.assign(stride * img.h, 0);
  const int bpp = img.channels;
  for (std::uint32_t y = 0; y < img.h; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* src = &raw[y * (stride + 1) + 1];
    unsigned char* out = &img.px[y * stride];
    const unsigned char* up = y ? &img.px[(y - 1) * stride] : nullptr;
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= std::size_t(bpp) ? out[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= std::size_t(bpp)) ? up[i - bpp] : 0;
      int v = src[i];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += paeth(a, b, c); break;
        default: return err = "bad filter type", false;
      }
      out[i] = static_cast<unsigned char>(v & 0xff);
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: png_check FILE.png [--width W] [--height H] [--min-ink FRACTION] [--min-colors N]\n");
    return 2;
  }
  std::uint32_t want_w = 0, want_h = 0;
  double min_ink = 0.02;  // at least 2 % of the pixels are not background
  std::size_t min_colors = 8;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--width") want_w = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
    else if (k == "--height") want_h = static_cast<std::uint32_t>(std::atoi(argv[i + 1]));
    else if (k == "--min-ink") min_ink = std::atof(argv[i + 1]);
    else if (k == "--min-colors") min_colors = static_cast<std::size_t>(std::atoi(argv[i + 1]));
    else return std::fprintf(stderr, "png_check: unknown option %s\n", k.c_str()), 2;
  }
  Image img;
  std::string err;
  if (!decode(argv[1], img, err)) {
    std::fprintf(stderr, "png_check: %s: %s\n", argv[1], err.c_str());
    return 2;
  }
  std::map<std::uint32_t, std::size_t> hist;
  const std::size_t n = std::size_t(img.w) * img.h;
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned char* p = &img.px[k * img.channels];
    std::uint32_t rgb;
    if (img.channels <= 2) rgb = p[0] * 0x010101u;
    else rgb = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
    ++hist[rgb];
  }
  std::size_t bg = 0;
  std::uint32_t bg_rgb = 0;
  for (const auto& [c, cnt] : hist)
    if (cnt > bg) bg = cnt, bg_rgb = c;
  const double ink = n ? 1.0 - double(bg) / double(n) : 0.0;
  std::printf("png_check: %s: %ux%u, %zu colours, background #%06x, ink %.2f %%\n", argv[1], img.w, img.h,
              hist.size(), bg_rgb, 100.0 * ink);
  bool ok = true;
  if ((want_w && img.w != want_w) || (want_h && img.h != want_h)) {
    std::printf("png_check: FAIL: size %ux%u, expected %ux%u\n", img.w, img.h, want_w, want_h);
    ok = false;
  }
  if (ink < min_ink) {
    std::printf("png_check: FAIL: blank (ink %.3f %% < %.3f %%)\n", 100 * ink, 100 * min_ink);
    ok = false;
  }
  if (hist.size() < min_colors) {
    std::printf("png_check: FAIL: only %zu colours (< %zu)\n", hist.size(), min_colors);
    ok = false;
  }
  return ok ? 0 : 1;
}
