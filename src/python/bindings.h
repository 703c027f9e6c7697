// What the Python module's files share: the numpy conversions, the scene argument every call takes
// (a Scene, or a path found as the library finds shipped files), the guard that turns Ctrl-C into a
// stop of the library's work, and each file's bind_* function that module.cc calls.
// Bindings only: every capability is the C++ library's (src/api/hummingbird/api.h).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Dense>
#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "hummingbird/api.h"

namespace hummingbird::python {
namespace py = pybind11;

// A copy of v as a 1-D float64 array; of M as a C-ordered 2-D one.
py::array_t<double> to_numpy(const Eigen::VectorXd& v);
py::array_t<double> to_numpy(const Eigen::MatrixXd& M);
// A JSON value as the Python object json.loads gives.
py::object to_python(const nlohmann::json& j);
// Python data (dict, list, numbers, str) as JSON, through json.dumps.
nlohmann::json to_json(const py::handle& value);

// A Scene, a str or an os.PathLike (loaded with api::shipped's rule): the scene file.
api::SceneFile scene_arg(const py::handle& scene);

// Ctrl-C while the library works: poll() (GIL held) runs Python's signal handlers; when one raises
// (KeyboardInterrupt), the error is kept and stop is set, so the flight, comparison or sweep ends at
// its next check. rethrow() (GIL held) raises the kept error after the work has returned.
class SignalWatch {
 public:
  std::atomic<bool> stop{false};
  void poll();
  void keep(py::error_already_set&& e);
  void rethrow();
  bool interrupted() const { return pending_ != nullptr; }

 private:
  std::unique_ptr<py::error_already_set> pending_;
};

// Runs work on a thread of its own with the GIL released, this (the caller's) thread polling Ctrl-C
// every 50 ms; on a KeyboardInterrupt, on_stop() asks the work to stop, it is waited for and then the
// KeyboardInterrupt is raised. For work that calls back into Python only from the thread it runs on
// after taking the GIL (a compare with a Python controller).
void run_interruptible(const std::function<void()>& work, const std::function<void()>& on_stop);

void bind_errors(py::module_& m);
void bind_scene(py::module_& m);
void bind_fly(py::module_& m);
void bind_analyze(py::module_& m);
void bind_simulation(py::module_& m);
void bind_sweep(py::module_& m);

}  // namespace hummingbird::python
