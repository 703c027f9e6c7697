/* create() rejects its config with its own message. */
#include <stdio.h>

#include "hummingbird/controller.h"
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  snprintf(e, n, "gain 'k' must be positive, got -3");
  return 0;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) { return HB_OK; }
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1), "create_fails", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
