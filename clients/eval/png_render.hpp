#pragma once
// PNG output of the evaluation figures: the SVG is rendered by Chromium in headless mode (Debian's
// `chromium` package; the browser tests use the same binary and flags). No image library is
// linked: Chromium's renderer draws exactly what a browser shows for the .svg/.html output.
#include <string>

#include "jointflow/status.hpp"

namespace jointflow::evaltool {

// The Chromium used: $JOINTFLOW_CHROMIUM when set, else /usr/bin/chromium, else `chromium` on PATH.
// Empty when none is found.
std::string find_chromium();

struct PngOptions {
  double timeout_s = 60;  // s, Chromium is killed after this long
};

// Renders `svg` (a complete <svg> element of width_px x height_px) into a PNG of exactly that
// size at `png_path`. Fails with a message naming what to install when Chromium is missing, and
// with Chromium's own log when it fails or writes nothing.
Status render_png(const std::string& svg, double width_px, double height_px, const std::string& png_path,
                  const PngOptions& opt = {});

// True when `path` ends in ".png" (any case).
bool is_png_path(const std::string& path);

}  // namespace jointflow::evaltool
