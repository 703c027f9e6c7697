// The extension module hummingbird._hummingbird, which hummingbird/__init__.py re-exports: each
// part of the library API is bound by a file of its own (errors, scene, fly, analyze and compare,
// simulation, sweep); this file only joins them and holds the shared conversions.
#include <pybind11/eval.h>

#include <chrono>
#include <future>
#include <thread>

#include "bindings.h"

namespace hummingbird::python {

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& M) {
  py::array_t<double> a({M.rows(), M.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) r(i, j) = M(i, j);
  return a;
}

py::object to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

nlohmann::json to_json(const py::handle& value) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(value).cast<std::string>());
}

api::SceneFile scene_arg(const py::handle& scene) {
  if (py::isinstance<api::SceneFile>(scene)) return scene.cast<api::SceneFile>();
  if (py::isinstance<py::str>(scene) || py::hasattr(scene, "__fspath__")) {
    const std::string path = py::module_::import("os").attr("fspath")(scene).cast<std::string>();
    py::gil_scoped_release nogil;
    return api::SceneFile::load(api::shipped(path));
  }
  throw py::type_error("expected a hummingbird.Scene or a scene file's path, got " +
                       py::str(py::type::of(scene)).cast<std::string>());
}

void SignalWatch::poll() {
  if (pending_ || PyErr_CheckSignals() == 0) return;
  keep(py::error_already_set());
}

void SignalWatch::keep(py::error_already_set&& e) {
  if (!pending_) pending_ = std::make_unique<py::error_already_set>(std::move(e));
  stop = true;
}

void SignalWatch::rethrow() {
  if (!pending_) return;
  py::error_already_set e = std::move(*pending_);
  pending_.reset();
  throw e;
}

void run_interruptible(const std::function<void()>& work, const std::function<void()>& on_stop) {
  std::packaged_task<void()> task(work);
  std::future<void> done = task.get_future();
  SignalWatch watch;
  {
    py::gil_scoped_release nogil;
    std::thread thread(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      py::gil_scoped_acquire gil;
      const bool was = watch.interrupted();
      watch.poll();
      if (!was && watch.interrupted()) on_stop();
    }
    thread.join();
  }
  watch.rethrow();
  done.get();  // The work's own exception, if any.
}

}  // namespace hummingbird::python

PYBIND11_MODULE(_hummingbird, m) {
  using namespace hummingbird::python;
  m.doc() =
      "Hummingbird: the AscTec Hummingbird quadrotor of AE483 Homework 2, flown in Simbody.\n\n"
      "load_scene, fly, analyze, compare, sweep and Simulation bind libhummingbird's C++ API; see\n"
      "docs/python.md.";
  m.attr("__version__") = HB_VERSION;
  bind_errors(m);
  bind_scene(m);
  bind_fly(m);
  bind_analyze(m);
  bind_simulation(m);
  bind_sweep(m);
}
