/* A working open-loop controller (ubar = (0, 0, 0, m g)) whose reported name differs from its file
 * name: renamed.so says "lqri_hover" (selectable by that name, as `plugins` lists it), odd_name.so
 * says a name with a newline and quotes (which must not break a plot script). */
#include "hummingbird/controller.h"
#ifdef HB_ODD_NAME
#define NAME "odd\nname 'with' \"quotes\""
#else
#define NAME "lqri_hover"
#endif
static double mg;
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) {
  mg = v->mass * v->gravity;
  return (void*)&mg;
}
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) {
  u[0] = u[1] = u[2] = 0;
  u[3] = mg;
  return HB_OK;
}
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {HB_CONTROLLER_ABI_VERSION_1,
                                      sizeof(hb_controller_api_v1),
                                      NAME,
                                      "open loop under another name",
                                      create,
                                      0,
                                      update,
                                      destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
