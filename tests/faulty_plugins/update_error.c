/* update() hovers until t = 0.5 s, then returns an error code with a message. */
#include <stdio.h>

#include "hummingbird/controller.h"
static double mg;
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  mg = v->mass * v->gravity;
  return (void*)&mg;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  u[0] = u[1] = u[2] = 0;
  u[3] = mg;
  if (t >= 0.5) {
    snprintf(e, n, "sensor timeout");
    return HB_ERROR;
  }
  return HB_OK;
}
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1), "update_error", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
