// Compiled into every executable of a sanitized build (INKMAT_SANITIZE, and so the fuzz build):
// the options the sanitizer runtimes start with. An ASAN_OPTIONS in the environment still
// overrides them one by one.
//
// intercept_tls_get_addr=0: up to GCC 13 and LLVM 16 (Debian 12 ships GCC 12 and clang 14) the
// runtime's __tls_get_addr interceptor takes a dynamic TLS block whose start lies at a certain
// offset in its page for a pre-2.25 glibc header and reads the two words before it as an address
// and a length. A malloc'd block lands there by chance, and the leak check at exit then dies with
// "Tracer caught signal 11" after every test of the process has passed (CI of bed1408,
// Marks/PlotFilesMatchThePng). Our dynamic TLS holds no heap pointer of its own, so leaving it
// unscanned hides no leak (make test-asan and the fuzz runs report the same with and without).

extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() { return "intercept_tls_get_addr=0"; }
