/* Hummingbird controller plugin ABI (C).
 *
 * What lives here: the one C struct a controller plugin hands the simulator, and the plain-C vehicle
 * description the simulator hands the plugin. How it fits: the host dlopen()s the plugin, calls its
 * exported `hummingbird_controller()` entry point, checks `abi_version` and `struct_size`, then calls
 * create / reset / update / destroy. Only C types cross this boundary (no Simbody, Eigen or STL).
 *
 * Notation is that of AE483 Homework 2: frame 0 is the space frame (z down, gravity along +z),
 * frame 1 the body frame (x forward, y right, z down, origin at the centre of mass).
 * The state is x = (o1 o2 o3, theta1 theta2 theta3, v1 v2 v3, w1 w2 w3):
 *   o     position of the body origin in frame 0 (m)
 *   theta ZYX Euler angles (rad): theta1 about z, theta2 about y, theta3 about x, R_1^0 = Rz Ry Rx
 *   v     linear velocity in frame 0 (m/s)
 *   w     angular velocity w_{0,1} in frame 1 (rad/s)
 * The controller returns the desired input ubar = (u1 u2 u3 u4): u1..u3 the rotor torque in frame 1
 * (N m), u4 the total thrust along -z1 (N). The simulator bounds it through the mixer (homework 1d).
 *
 * ABI version 2 (this header's hb_controller_api) hands the controller the scene's reference, the path
 * it should follow: create() gets it at t = 0 (a hover design needs its yaw) and update() at every t.
 * The host still loads and flies version-1 plugins (hb_controller_api_v1 below); they see no reference.
 * Migrating a v1 plugin: see docs/controllers.md, "ABI versions".
 *
 * Running in parallel (`hummingbird sweep --jobs N`): the host opens a plugin once and makes one
 * instance per flight, and flies several flights at once on different threads. A plugin must
 * therefore keep all mutable state inside its instance: instances share no mutable state (no
 * non-const globals or statics, no shared caches without their own locking). reset(), update() and
 * destroy() of DIFFERENT instances may run at the same time on different threads; calls on ONE
 * instance never overlap. create() calls are serialized by the host (so a design step may call
 * non-reentrant libraries such as LAPACK or SLICOT there). The shipped plugins meet this.
 */
#ifndef HUMMINGBIRD_CONTROLLER_H_
#define HUMMINGBIRD_CONTROLLER_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever hb_controller_api, hb_vehicle or hb_reference changes layout or meaning. */
#define HB_CONTROLLER_ABI_VERSION 2u
/* The first ABI (no reference), which the host still loads: see hb_controller_api_v1. */
#define HB_CONTROLLER_ABI_VERSION_1 1u

#define HB_STATE_SIZE 12
#define HB_INPUT_SIZE 4
#define HB_ROTOR_COUNT 4

/* Return codes of reset() and update(). */
#define HB_OK 0
#define HB_ERROR 1

#if defined(_WIN32)
#define HB_EXPORT __declspec(dllexport)
#else
#define HB_EXPORT __attribute__((visibility("default")))
#endif

/* Rotor spin direction about its thrust axis a (homework 1): a CCW rotor's reaction torque is
 * -kM sigma^2 a, a CW rotor's +kM sigma^2 a. */
typedef enum hb_spin { HB_SPIN_CCW = 0, HB_SPIN_CW = 1 } hb_spin;

typedef struct hb_rotor {
  double position[3]; /* p_i in frame 1 (m) */
  double axis[3];     /* unit thrust axis a_i in frame 1 */
  int32_t spin;       /* hb_spin */
} hb_rotor;

typedef struct hb_vehicle {
  double mass;       /* m (kg) */
  double gravity;    /* g (m/s^2), along +z of frame 0 */
  double inertia[9]; /* J in frame 1, row-major 3x3 (kg m^2) */
  double kF;         /* thrust coefficient (N/(rad/s)^2) */
  double kM;         /* reaction-torque coefficient (N m/(rad/s)^2) */
  double sigma_max;  /* largest rotor spin rate (rad/s) */
  double W[16];      /* the mixer u = W s, row-major 4x4, built by the host from the rotors */
  hb_rotor rotors[HB_ROTOR_COUNT];
} hb_vehicle;

/* The reference at one time t: the flat outputs of the path (Mellinger and Kumar, ICRA 2011), frame 0
 * (z down), SI units. Without a reference: section in the scene it is hover at the origin with yaw 0
 * (every entry 0). Past the end of a finite reference (waypoints, a file) its last point, at rest. */
typedef struct hb_reference {
  double o[3];    /* o_des: desired position (m) */
  double v[3];    /* v_des = d o_des / dt (m/s) */
  double a[3];    /* acceleration (m/s^2) */
  double jerk[3]; /* m/s^3 */
  double snap[3]; /* m/s^4 */
  double yaw;              /* desired theta1 (rad) */
  double yaw_rate;         /* rad/s */
  double yaw_acceleration; /* rad/s^2 */
} hb_reference;

typedef struct hb_controller_api {
  uint32_t abi_version; /* HB_CONTROLLER_ABI_VERSION the plugin was built against */
  uint32_t struct_size; /* sizeof(hb_controller_api) the plugin was built against */
  const char* name;     /* short name, e.g. "lqr_hover" */
  const char* description;

  /* Make an instance. config_json is the scene's controller.config as JSON text ("{}" when empty);
   * dt the control period (s). On failure return NULL and write a message (NUL-terminated) into
   * error[0..error_size).
   * reference0 is the reference at t = 0. */
  void* (*create)(const hb_vehicle* vehicle, const char* config_json, double dt,
                  const hb_reference* reference0, char* error, size_t error_size);
  /* Forget any internal state (integrators, filters) before a new run. May be NULL. */
  int (*reset)(void* self, char* error, size_t error_size);
  /* One control sample: state x and the reference at time t (s) in, desired input ubar out. Returns
   * HB_OK, or HB_ERROR with a message in error. */
  int (*update)(void* self, double t, const double x[HB_STATE_SIZE], const hb_reference* reference,
                double ubar[HB_INPUT_SIZE], char* error, size_t error_size);
  void (*destroy)(void* self);
} hb_controller_api;

/* ABI version 1, as plugins built before the reference was part of the ABI hand it over: the same
 * fields without the reference arguments (abi_version HB_CONTROLLER_ABI_VERSION_1, struct_size
 * sizeof(hb_controller_api_v1)). The host flies them with the reference left out. */
typedef struct hb_controller_api_v1 {
  uint32_t abi_version;
  uint32_t struct_size;
  const char* name;
  const char* description;
  void* (*create)(const hb_vehicle* vehicle, const char* config_json, double dt, char* error,
                  size_t error_size);
  int (*reset)(void* self, char* error, size_t error_size);
  int (*update)(void* self, double t, const double x[HB_STATE_SIZE], double ubar[HB_INPUT_SIZE], char* error,
                size_t error_size);
  void (*destroy)(void* self);
} hb_controller_api_v1;

/* The one symbol a plugin exports. It returns its hb_controller_api (or, for a version-1 plugin, its
 * hb_controller_api_v1: the host reads abi_version first, at the same place in both). */
typedef const hb_controller_api* (*hb_controller_entry_fn)(void);
#define HB_CONTROLLER_ENTRY_SYMBOL "hummingbird_controller"

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HUMMINGBIRD_CONTROLLER_H_ */
