/* __hummingbird__.mex: the MEX file Octave calls, built with `mkoctfile --mex`. It opens the gateway,
 * libhummingbird_octave.so beside it, with RTLD_DEEPBIND and hands every call to its mexFunction.
 * Why: Octave itself links liblapack.so.3 (OpenBLAS once installed), so in Octave's global scope
 * Simbody's dgetrf_ would bind to OpenBLAS and a flight would differ from the CLI's in the last
 * bits. RTLD_DEEPBIND puts the gateway's own scope, which exports the reference LAPACK and BLAS it
 * carries, ahead of the global one for every library it brings in (Simbody's too). Linux (glibc) only;
 * MATLAB users build the gateway's sources as the MEX file itself (docs/octave.md). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "mex.h"

typedef void (*hb_gateway)(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]);
static hb_gateway gateway = NULL;

static void load_gateway(void) {
  Dl_info info;
  char self[PATH_MAX], lib[PATH_MAX + 64];
  if (!dladdr((void*)&load_gateway, &info) || !info.dli_fname || !realpath(info.dli_fname, self))
    mexErrMsgIdAndTxt("hummingbird:load", "__hummingbird__.mex cannot find its own file");
  char* slash = strrchr(self, '/');
  if (slash) *slash = '\0';
  strcpy(lib, self);
  strcat(lib, "/libhummingbird_octave.so");
  void* handle = dlopen(lib, RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  if (!handle) mexErrMsgIdAndTxt("hummingbird:load", "cannot load %s: %s", lib, dlerror());
  gateway = (hb_gateway)dlsym(handle, "mexFunction");
  if (!gateway) mexErrMsgIdAndTxt("hummingbird:load", "%s has no mexFunction: %s", lib, dlerror());
}

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  if (!gateway) load_gateway();
  gateway(nlhs, plhs, nrhs, prhs);
}
