/* A would-be hummingbird_render.so: the version string IMPOSTOR_VERSION, no create function, and a
   constructor that writes the file named by $HB_TEST_MARKER, which shows whether it was ever loaded. */
#include <stdio.h>
#include <stdlib.h>

__attribute__((visibility("default"))) const char hb_render_module_abi[] = IMPOSTOR_VERSION;

__attribute__((constructor)) static void mark(void) {
  const char* path = getenv("HB_TEST_MARKER");
  FILE* f = path ? fopen(path, "w") : NULL;
  if (f) {
    fputs("the impostor module's constructor ran\n", f);
    fclose(f);
  }
}
