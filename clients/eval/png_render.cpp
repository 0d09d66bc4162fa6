// PNG through headless Chromium (see png_render.hpp).
#include "png_render.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

namespace jointflow::evaltool {
namespace {

namespace fs = std::filesystem;

bool executable(const std::string& p) { return !p.empty() && ::access(p.c_str(), X_OK) == 0; }

std::string tail_of_file(const std::string& path, std::size_t max_chars) {
  std::ifstream f(path);
  std::ostringstream ss;
  ss << f.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  return s;
}

// A private temporary folder, removed when this goes out of scope.
struct TempDir {
  std::string path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "jointflow-eval-png.XXXXXX").string();
    if (::mkdtemp(tmpl.data())) path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

}  // namespace

bool is_png_path(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".png";
}

std::string find_chromium() {
  if (const char* env = std::getenv("JOINTFLOW_CHROMIUM"); env && *env) return executable(env) ? env : "";
  if (executable("/usr/bin/chromium")) return "/usr/bin/chromium";
  if (const char* path = std::getenv("PATH")) {
    std::stringstream ss(path);
    std::string dir;
    while (std::getline(ss, dir, ':'))
      if (!dir.empty() && executable(dir + "/chromium")) return dir + "/chromium";
  }
  return "";
}

Status render_png(const std::string& svg, double width_px, double height_px, const std::string& png_path,
                  const PngOptions& opt) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) {
    const char* env = std::getenv("JOINTFLOW_CHROMIUM");
    return Status::io(png_path + ": PNG output needs Chromium, and " +
                      (env && *env ? std::string("JOINTFLOW_CHROMIUM=") + env + " is not an executable"
                                   : std::string("neither /usr/bin/chromium nor chromium on PATH exists")) +
                      " (Debian: apt-get install chromium); or write .svg / .html instead");
  }
  const int w = static_cast<int>(std::lround(width_px)), h = static_cast<int>(std::lround(height_px));
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    return Status::invalid(png_path + ": figure size " + std::to_string(w) + "x" + std::to_string(h) + " px is out of range");
  TempDir tmp;
  if (tmp.path.empty()) return Status::io(std::string("cannot create a temporary folder: ") + std::strerror(errno));
  const std::string page = tmp.path + "/figure.svg", shot = tmp.path + "/figure.png", log = tmp.path + "/chromium.log";
  {
    std::ofstream f(page, std::ios::binary);
    if (!(f << svg) || !f.flush()) return Status::io(page + ": cannot write");
  }
  // The flags of the project's browser tests; a fresh profile so no user state is read or kept,
  // and no network use (the page is a local file with no external references).
  std::vector<std::string> args = {chromium,
                                   "--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--disable-quic",
                                   "--no-first-run",
                                   "--disable-background-networking",
                                   "--disable-component-update",
                                   "--disable-sync",
                                   "--hide-scrollbars",
                                   "--user-data-dir=" + tmp.path + "/profile",
                                   "--window-size=" + std::to_string(w) + "," + std::to_string(h),
                                   "--screenshot=" + shot,
                                   "file://" + page};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return Status::io(std::string("cannot start Chromium: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    ::setpgid(0, 0);  // its own process group: a timeout kills Chromium's helpers too
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.timeout_s);
  int st = 0;
  bool timed_out = false;
  while (true) {
    const pid_t r = ::waitpid(pid, &st, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) break;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-pid, SIGKILL);
      ::waitpid(pid, &st, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string why = timed_out ? "did not finish within " + std::to_string(static_cast<int>(opt.timeout_s)) + " s"
                          : !WIFEXITED(st) ? "was killed by a signal"
                          : WEXITSTATUS(st) != 0 ? "exited with " + std::to_string(WEXITSTATUS(st))
                                                  : "";
  std::error_code ec;
  if (!why.empty() || !fs::exists(shot, ec) || fs::file_size(shot, ec) == 0)
    return Status::io(png_path + ": " + chromium + " " + (why.empty() ? "wrote no screenshot" : why) +
                      "; its log: " + tail_of_file(log, 800));
  fs::copy_file(shot, png_path, fs::copy_options::overwrite_existing, ec);
  if (ec) return Status::io(png_path + ": cannot write: " + ec.message());
  return Status::ok();
}

}  // namespace jointflow::evaltool
