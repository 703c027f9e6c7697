/* A shared library without the hummingbird_controller entry point. */

__attribute__((visibility("default"))) int some_other_function(void) { return 42; }
