// hummingbird_analyze's command: homework problems 1, 3 and 4 for a scene (api::analyze) as a struct
// of matrices: W, W_inv, det_W, the hover point, Ac, Bc, Ad, Bd, the dlqr gain Kd and its P, Qd, Rd, dt.
#include "commands.h"
#include "hummingbird/api.h"

namespace hummingbird::octave {

mxArray* analyze_command(int nrhs, const mxArray* prhs[]) {
  if (nrhs < 2) throw UsageError("hummingbird_analyze(scene_path): scene_path is missing");
  const api::SceneFile file = api::SceneFile::load(api::shipped(string_arg(prhs[1], "scene_path")));
  const Analysis a = api::analyze(file.scene());
  StructBuilder s;
  s.add("W", to_mx(Eigen::MatrixXd(a.W)));
  s.add("W_inv", to_mx(Eigen::MatrixXd(a.W_inv)));
  s.add("det_W", to_mx(a.det_W));
  s.add("x_hover", to_mx(Eigen::MatrixXd(a.design.hover.x)));
  s.add("u_hover", to_mx(Eigen::MatrixXd(a.design.hover.u)));
  s.add("s_hover", to_mx(Eigen::MatrixXd(a.design.hover.bounded.s)));
  s.add("sigma_hover", to_mx(Eigen::MatrixXd(a.design.hover.bounded.sigma)));
  s.add("Ac", to_mx(Eigen::MatrixXd(a.design.continuous.Ac)));
  s.add("Bc", to_mx(Eigen::MatrixXd(a.design.continuous.Bc)));
  s.add("Ad", to_mx(Eigen::MatrixXd(a.design.discrete.Ad)));
  s.add("Bd", to_mx(Eigen::MatrixXd(a.design.discrete.Bd)));
  s.add("Kd", to_mx(Eigen::MatrixXd(a.design.lqr.Kd)));
  s.add("P", to_mx(Eigen::MatrixXd(a.design.lqr.P)));
  s.add("Qd", to_mx(a.settings.Qd));
  s.add("Rd", to_mx(a.settings.Rd));
  s.add("dt", to_mx(a.scene.simulation.dt));
  s.add("json", to_mx(analysis_json(a).dump(2)));
  return s.release();
}

}  // namespace hummingbird::octave
