// Writes small synthetic inputs for the plot tests into a folder: an angle CSV in
// jointflow-offline's layout with a "slip" at 20 s, a reference CSV, a params-out CSV and a sweep
// CSV. Synthetic so the browser test does not depend on the estimator's current accuracy.
#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_plot_fixtures OUT_DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const double pi = 3.14159265358979323846;
  const double rate = 100.0, seconds = 40.0, slip_t = 20.0;
  FILE* a = std::fopen((dir + "/angles.csv").c_str(), "w");
  FILE* r = std::fopen((dir + "/ref.csv").c_str(), "w");
  FILE* p = std::fopen((dir + "/params.csv").c_str(), "w");
  FILE* s = std::fopen((dir + "/sweep.csv").c_str(), "w");
  if (!a || !r || !p || !s) {
    std::fprintf(stderr, "make_plot_fixtures: cannot write into %s\n", dir.c_str());
    return 1;
  }
  std::fprintf(a, "t,angle_deg,angle_gyro_deg,angle_acc_deg,params_version,status,zero\n");
  std::fprintf(r, "t,ref_deg\n");
  for (int k = 0; k < static_cast<int>(seconds * rate); ++k) {
    const double t = k / rate;
    const double ref = 40.0 * std::sin(2 * pi * 0.4 * t) + 10.0 * std::sin(2 * pi * 1.1 * t);
    // Estimate: offset 5 deg, small ripple, no output for the first 2 s, and after the slip an
    // error that decays over ~4 s.
    double err = 0.8 * std::sin(2 * pi * 3.0 * t);
    if (t > slip_t) err += 25.0 * std::exp(-(t - slip_t) / 1.2);
    const int version = static_cast<int>(t / 5.0) + (t > slip_t + 1.0 ? 1 : 0);
    if (t < 2.0)
      std::fprintf(a, "%.3f,,,,0,initialising,uncalibrated\n", t);
    else
      std::fprintf(a, "%.3f,%.5f,%.5f,%.5f,%d,tracking,uncalibrated\n", t, ref + 5.0 + err, ref + 5.0, ref + 5.0 + err, version);
    std::fprintf(r, "%.3f,%.5f\n", t, ref);
  }
  std::fprintf(p, "index,t_begin,t_end,fit_first_sample,fit_last_sample,j_t_x,j_t_y,j_t_z,j_s_x,j_s_y,j_s_z,"
                  "o_t_x,o_t_y,o_t_z,o_s_x,o_s_y,o_s_z,cost_j,cost_o,status,version,note\n");
  for (int w = 0; w < 8; ++w) {
    const double t0 = w * 5.0, t1 = t0 + 5.0;
    const double tilt = (w >= 4 ? 50.0 : 1.0 * w) * pi / 180.0;
    const char* status = w == 0 ? "held" : (w == 4 ? "slip_refit" : "fitted");
    std::fprintf(p, "%d,%.3f,%.3f,%d,%d,%.6f,%.6f,0,0,0,1,0.1,0,0,-0.1,0,0,0.05,0.4,%s,%d,\"note, quoted\"\n", w, t0,
                 t1, w * 500, w * 500 + 499, std::cos(tilt), std::sin(tilt), status, w);
  }
  std::fprintf(s, "window,order,cost_j_rad_s,cost_o_m_s2,pearson_r,rmse_deg,offset_deg,sign,windows,fitted,runtime_s,error\n");
  const int windows[] = {100, 200, 500, 1000}, orders[] = {1, 2, 6};
  for (int w : windows)
    for (int o : orders)
      std::fprintf(s, "%d,%d,%.5f,%.5f,%.5f,%.4f,0,1,10,9,0.1,\n", w, o, 0.2 / std::sqrt(w / 100.0) + 0.02 / o,
                   1.5 - 0.1 * o + 100.0 / w, 0.9 + 0.01 * o - 2.0 / w, 4.0 - 0.3 * o + 200.0 / w);
  std::fclose(a);
  std::fclose(r);
  std::fclose(p);
  std::fclose(s);
  return 0;
}
