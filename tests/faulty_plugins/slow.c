/* update() hangs (sleeps 30 s) from t = 0.2 s on: the host's time limit must stop the run. */
#include <unistd.h>

#include "hummingbird/controller.h"
static double mg;
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  mg = v->mass * v->gravity;
  return (void*)&mg;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  if (t >= 0.2) sleep(30);
  u[0] = u[1] = u[2] = 0;
  u[3] = mg;
  return HB_OK;
}
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1), "slow", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
