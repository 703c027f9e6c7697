/* A hovering controller (ubar = [0, 0, 0, m g]) that ends the process on purpose, for the tests of
 * host/plugin_fault.h. config: {"mode": M, "at": T, "mass_above": m, "in": "update"|"create"|"reset"}
 * M: exit0, exit3, quick_exit, abort, segv (a write through NULL), raise_segv, fpe, stack (endless
 * recursion), kill (raise(SIGKILL)), _exit0. It crashes only when the vehicle's mass exceeds
 * mass_above (default: always), in update() from t >= at (default 0.3 s), or in create()/reset(). */
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hummingbird/controller.h"

typedef struct {
  double mg, at;
  int armed;
  char mode[32], in[16];
} Crash;

static void text_of(const char* json, const char* key, char* out, size_t n) {
  const char* p = strstr(json, key);
  out[0] = 0;
  if (!p || !(p = strchr(p + strlen(key), ':')) || !(p = strchr(p, '"'))) return;
  ++p;
  size_t k = 0;
  while (*p && *p != '"' && k + 1 < n) out[k++] = *p++;
  out[k] = 0;
}
static double number_of(const char* json, const char* key, double otherwise) {
  const char* p = strstr(json, key);
  if (!p || !(p = strchr(p + strlen(key), ':'))) return otherwise;
  return strtod(p + 1, NULL);
}
static volatile int sink;
static int recurse(int n) {
  volatile char pad[4096];
  pad[0] = (char)n;
  return recurse(n + 1) + pad[0];
}
static void crash(const Crash* c) {
  if (!strcmp(c->mode, "exit0")) exit(0);
  if (!strcmp(c->mode, "exit3")) exit(3);
  if (!strcmp(c->mode, "quick_exit")) quick_exit(0);
  if (!strcmp(c->mode, "abort")) abort();
  if (!strcmp(c->mode, "segv")) *(volatile int*)0 = 1;
  if (!strcmp(c->mode, "raise_segv")) raise(SIGSEGV);
  if (!strcmp(c->mode, "fpe")) {
    volatile int zero = 0, seven = 7; /* Not 1 / zero: gcc computes that without dividing. */
    sink = seven / zero;
  }
  if (!strcmp(c->mode, "stack")) sink = recurse(0);
  if (!strcmp(c->mode, "kill")) raise(SIGKILL);
  if (!strcmp(c->mode, "_exit0")) _exit(0);
}
static void* create(const hb_vehicle* v, const char* config, double dt, char* e, size_t n) {
  Crash* c = calloc(1, sizeof *c);
  c->mg = v->mass * v->gravity;
  c->at = number_of(config, "\"at\"", 0.3);
  c->armed = v->mass > number_of(config, "\"mass_above\"", -1);
  text_of(config, "\"mode\"", c->mode, sizeof c->mode);
  text_of(config, "\"in\"", c->in, sizeof c->in);
  if (c->armed && !strcmp(c->in, "create")) crash(c);
  return c;
}
static int reset(void* s, char* e, size_t n) {
  Crash* c = s;
  if (c->armed && !strcmp(c->in, "reset")) crash(c);
  return HB_OK;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  Crash* c = s;
  if (c->armed && !c->in[0] && t >= c->at - 1e-9) crash(c);
  u[0] = u[1] = u[2] = 0;
  u[3] = c->mg;
  return HB_OK;
}
static void destroy(void* s) { free(s); }
static const hb_controller_api_v1 api = {HB_CONTROLLER_ABI_VERSION_1,
                                      sizeof(hb_controller_api_v1),
                                      "crash",
                                      "ends the process on purpose",
                                      create,
                                      reset,
                                      update,
                                      destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
