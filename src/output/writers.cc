// state.csv rows are formatted with std::to_chars (shortest round-trip text) and written with one
// write(2) per row, so a stopped run keeps every whole row and CSV costs little next to Simbody.
#include "output/writers.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "scene/scene_overrides.h"

namespace hummingbird {
namespace fs = std::filesystem;

const char* const kStateCsvColumns =
    "t,o1,o2,o3,theta1,theta2,theta3,v1,v2,v3,w1,w2,w3,u1,u2,u3,u4,sigma1,sigma2,sigma3,sigma4";

const char* version() { return HB_VERSION; }

std::string format_double(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

RowFile::RowFile(const std::string& path, const std::string& header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot write '" + path + "': " + std::strerror(errno));
  write_row(header.data(), header.size());
}

RowFile::~RowFile() {
  if (fd_ >= 0) ::close(fd_);
}

void RowFile::write_row(const char* data, size_t size) {
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': the file was closed after an error");
  // Where the rows end now: another process (a sweep's flights) or a fault handler may have
  // appended through a shared descriptor since our last row.
  const off_t at = ::lseek(fd_, 0, SEEK_CUR);
  if (at >= 0) size_ = at;
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    const int err = n < 0 ? errno : ENOSPC;
    // Cut a partial row back, so the file ends with the last whole row.
    const bool cut = done == 0 || ::ftruncate(fd_, size_) == 0;
    ::close(fd_);
    fd_ = -1;
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(err) +
                      (cut ? "" : " (and its last, partial row could not be removed)"));
  }
  size_ += static_cast<off_t>(size);
}

namespace {

// One CSV row built in place, as state.csv and measured.csv write theirs: each number as its
// shortest round-trip text followed by a comma, the last comma turned into the row's newline.
class CsvRow {
 public:
  void put(double x) {
    p_ = std::to_chars(p_, end_, x).ptr;
    *p_++ = ',';
  }
  // One write(2) of the whole row (at least one number was put).
  void write_to(RowFile& file) {
    p_[-1] = '\n';
    file.write_row(row_, static_cast<size_t>(p_ - row_));
  }

 private:
  char row_[1024];  // 36 numbers of at most 24 characters and a comma each: 900 bytes at the most.
  char* p_ = row_;
  char* const end_ = row_ + sizeof row_;
};

}  // namespace

CsvWriter::CsvWriter(const std::string& path, bool motor_lag, bool reference)
    : file_(path, std::string(kStateCsvColumns) + ",ubar1,ubar2,ubar3,ubar4" +
                      (motor_lag ? ",sigma_cmd1,sigma_cmd2,sigma_cmd3,sigma_cmd4" : "") +
                      (reference ? ",o_des1,o_des2,o_des3,v_des1,v_des2,v_des3,yaw_des" : "") + "\n"),
      motor_lag_(motor_lag),
      reference_(reference) {}

CsvWriter CsvWriter::for_scene(const std::string& path, const Scene& scene) {
  return CsvWriter(path, scene.effects.motors.on(), scene.reference.moving());
}

void CsvWriter::on_sample(const Sample& s) {
  CsvRow row;
  row.put(s.t);
  for (int i = 0; i < 12; ++i) row.put(s.x(i));
  for (int i = 0; i < 4; ++i) row.put(s.input.u(i));
  for (int i = 0; i < 4; ++i) row.put(motor_lag_ ? s.sigma(i) : s.input.sigma(i));
  for (int i = 0; i < 4; ++i) row.put(s.input.u_desired(i));
  if (motor_lag_)
    for (int i = 0; i < 4; ++i) row.put(s.input.sigma(i));
  if (reference_) {
    for (int i = 0; i < 3; ++i) row.put(s.ref.o(i));
    for (int i = 0; i < 3; ++i) row.put(s.ref.v(i));
    row.put(s.ref.yaw);
  }
  row.write_to(file_);
}

MeasuredCsvWriter::MeasuredCsvWriter(const std::string& path)
    : file_(path, "t,o1,o2,o3,theta1,theta2,theta3,v1,v2,v3,w1,w2,w3\n") {}

void MeasuredCsvWriter::on_sample(const Sample& s) {
  CsvRow row;
  row.put(s.t);
  for (int i = 0; i < 12; ++i) row.put(s.y(i));
  row.write_to(file_);
}

std::string ReservedFile::dump_json(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

ReservedFile::ReservedFile(const std::string& dir, const std::string& name, size_t bytes)
    : tmp_(dir + "/." + name + ".reserved"), path_(dir + "/" + name) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': " + std::strerror(errno));
  const int err = ::posix_fallocate(fd_, 0, static_cast<off_t>(std::max(bytes, kMinBytes)));
  if (err != 0 && err != EOPNOTSUPP && err != EINVAL) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
    fd_ = -1;
    throw OutputError("cannot reserve space for '" + path_ + "': " + std::strerror(err));
  }
}

ReservedFile::~ReservedFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void ReservedFile::write(const std::string& text) {
  if (fd_ < 0) throw OutputError("cannot write '" + path_ + "': already written or failed");
  size_t done = 0;
  int err = 0;
  while (done < text.size()) {
    const ssize_t n = ::pwrite(fd_, text.data() + done, text.size() - done, static_cast<off_t>(done));
    if (n > 0) {
      done += static_cast<size_t>(n);
    } else if (!(n < 0 && errno == EINTR)) {
      err = n < 0 ? errno : ENOSPC;
      break;
    }
  }
  if (!err && ::ftruncate(fd_, static_cast<off_t>(text.size())) != 0) err = errno;
  if (::close(fd_) != 0 && !err) err = errno;
  fd_ = -1;
  if (!err && ::rename(tmp_.c_str(), path_.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp_.c_str());
    throw OutputError("cannot write '" + path_ + "': " + std::strerror(err));
  }
}

namespace {
nlohmann::json vec(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}
nlohmann::json rows(const Eigen::MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) j.push_back(vec(M.row(r).transpose()));
  return j;
}
}  // namespace

nlohmann::json vehicle_json(const Vehicle& v) {
  nlohmann::json rotors = nlohmann::json::array();
  for (const Rotor& r : v.rotors)
    rotors.push_back({{"position", vec(r.position)},
                      {"axis", vec(r.axis)},
                      {"spin", r.spin == Spin::kCcw ? "ccw" : "cw"}});
  return {{"mass", v.m}, {"gravity", v.g},           {"inertia", rows(v.J)}, {"kF", v.kF},
          {"kM", v.kM},  {"sigma_max", v.sigma_max}, {"rotors", rotors}};
}

nlohmann::json scene_json(const Scene& s) {
  nlohmann::json j;
  j["scene"] = s.path;
  j["name"] = s.name;
  j["vehicle"] = vehicle_json(s.vehicle);
  j["initial_state"] = {{"o", vec(s.x0.segment<3>(kO))},
                        {"theta", vec(s.x0.segment<3>(kTheta))},
                        {"v", vec(s.x0.segment<3>(kV))},
                        {"w", vec(s.x0.segment<3>(kW))}};
  j["simulation"] = {{"duration", s.simulation.duration},
                     {"dt", s.simulation.dt},
                     {"integrator", s.simulation.integrator},
                     {"accuracy", s.simulation.accuracy}};
  j["controller_settings"] = {{"plugin", s.controller.plugin},
                              {"config", nlohmann::json::parse(s.controller.config_json)},
                              {"time_limit", s.controller.time_limit}};
  j["limits"] = {
      {"position", s.limits.position}, {"speed", s.limits.speed}, {"angular_speed", s.limits.angular_speed}};
  nlohmann::json camera = {{"follow", s.output.camera_follow}};
  if (s.output.camera_position) camera["position"] = vec(*s.output.camera_position);
  if (s.output.camera_target) camera["target"] = vec(*s.output.camera_target);
  j["output"] = {{"fps", s.output.fps},
                 {"width", s.output.width},
                 {"height", s.output.height},
                 {"antialias", s.output.antialias},
                 {"camera", camera}};
  // The realism effects as flown (all zero: the homework's ideal model).
  const Effects& e = s.effects;
  j["motors"] = {{"time_constant", e.motors.time_constant}};
  j["aero"] = {{"rotor_drag", e.aero.rotor_drag}, {"body_drag", vec(e.aero.body_drag)}};
  j["wind"] = {{"velocity", vec(e.wind.velocity)},
               {"gusts",
                {{"std", vec(e.wind.gusts.std)},
                 {"correlation_time", e.wind.gusts.correlation_time},
                 {"seed", e.wind.gusts.seed}}}};
  j["sensors"] = {{"noise_std",
                   {{"o", s.sensors.std_o},
                    {"theta", s.sensors.std_theta},
                    {"v", s.sensors.std_v},
                    {"w", s.sensors.std_w}}},
                  {"delay_samples", s.sensors.delay_samples},
                  {"seed", s.sensors.seed}};
  j["ground"] = s.ground.on ? nlohmann::json{{"height", s.ground.height}} : nlohmann::json();
  j["overrides"] = overrides_json(s.overrides);  // What --set changed from the file, in order.
  return j;
}

nlohmann::json summary_json(const Scene& scene, const std::string& controller, const RunResult& r,
                            const SamplesReport& samples) {
  nlohmann::json j = scene_json(scene);
  j["version"] = version();
  j["controller"] = controller;
  j["status"] = to_string(r.outcome);
  j["message"] = r.message;
  j["samples"] = samples.samples;
  j["saturation_fraction"] = r.saturation_fraction;
  j["integrator_steps"] = r.integrator_steps;
  j["wall_time_s"] = r.wall_time_s;
  if (samples.samples > 0) {
    const State12& x = samples.x_last;
    j["final_state"] = {{"t", samples.t_last},
                        {"o", vec(x.segment<3>(kO))},
                        {"theta", vec(x.segment<3>(kTheta))},
                        {"v", vec(x.segment<3>(kV))},
                        {"w", vec(x.segment<3>(kW))}};
    j["peak_sigma"] = samples.peak_sigma;
  }
  j["target"] = target_json(samples.target);
  j["tracking"] = tracking_json(samples.tracking);
  return j;
}

nlohmann::json summary_json(const Scene& scene, const std::string& controller, const RunResult& r) {
  return summary_json(scene, controller, r, samples_report(scene, r));
}

nlohmann::json tracking_json(const TrackingReport& t) {
  const auto block = [](const TrackingErrors& e) {
    if (e.samples == 0)
      return nlohmann::json{{"rms_position_error", nullptr}, {"max_position_error", nullptr}, {"rms_yaw_error", nullptr}};
    return nlohmann::json{{"rms_position_error", e.rms_position_error},
                          {"max_position_error", e.max_position_error},
                          {"rms_yaw_error", e.rms_yaw_error}};
  };
  return {{"whole", block(t.whole)}, {"second_half", block(t.second_half)}};
}

nlohmann::json target_json(const TargetReport& t) {
  const auto optional = [](const std::optional<double>& x) {
    return x ? nlohmann::json(*x) : nlohmann::json();
  };
  return {{"o", vec(t.target.o)},
          {"yaw", t.target.yaw},
          {"reached", t.reached},
          {"settle_time", optional(t.settle_time)},
          {"final_position_error", optional(t.final_position_error)},
          {"final_attitude_error", optional(t.final_attitude_error)}};
}

}  // namespace hummingbird
