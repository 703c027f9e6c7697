/* update() returns NaN in ubar3 from t = 0.25 s on. */
#include <math.h>

#include "hummingbird/controller.h"
static double mg;
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  mg = v->mass * v->gravity;
  return (void*)&mg;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  u[0] = u[1] = 0;
  u[2] = t >= 0.25 ? NAN : 0;
  u[3] = mg;
  return HB_OK;
}
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1), "nan_output", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
