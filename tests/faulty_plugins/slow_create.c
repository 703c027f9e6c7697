/* create() hangs (sleeps 30 s): the host holds create() to controller.time_limit, and a stop request
   ends it. With HB_TEST_MARKER set, create() first creates that file (with the pid), so a test knows
   the call has begun. */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "hummingbird/controller.h"
static double mg;
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  const char* marker = getenv("HB_TEST_MARKER");
  if (marker) {
    FILE* f = fopen(marker, "a");
    if (f) {
      fprintf(f, "%d\n", (int)getpid());
      fclose(f);
    }
  }
  sleep(30);
  mg = v->mass * v->gravity;
  return (void*)&mg;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  u[0] = u[1] = u[2] = 0;
  u[3] = mg;
  return HB_OK;
}
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1), "slow_create", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
