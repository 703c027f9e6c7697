/* A plugin whose descriptor has another size (an older or newer header): refused at load. */
#include "hummingbird/controller.h"
static void* create(const hb_vehicle* v, const char* c, double dt, char* e, size_t n) { return (void*)1; }
static int update(void* s, double t, const double* x, double* u, char* e, size_t n) { return HB_OK; }
static void destroy(void* s) {}
static const hb_controller_api_v1 api = {
    HB_CONTROLLER_ABI_VERSION_1, sizeof(hb_controller_api_v1) - 8, "wrong_size", "", create, 0, update, destroy};
HB_EXPORT const hb_controller_api_v1* hummingbird_controller(void) { return &api; }
