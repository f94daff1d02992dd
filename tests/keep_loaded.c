// LD_PRELOADed into the ASan pass's tests (CMakePresets.json, the asan test preset): dlclose
// does nothing, so no library is unloaded before LeakSanitizer's check at exit. Lavapipe
// (mesa-vulkan-drivers 22.3.6-1+deb12u2, on a CPU with AVX-512) allocates a block once per load
// that it never frees, and the Vulkan loader unloads it with each instance, so LeakSanitizer
// reported 128 bytes from an unknown module in every process that made an instance (a test, or
// the command a CLI test runs). Kept loaded, the block stays reachable from lavapipe's globals;
// our own leaks are still reported, and leaked Vulkan objects are the validation layer's to
// report. Built without sanitizers: it runs before the ASan runtime is set up.
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
