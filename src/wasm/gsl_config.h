/* feedcov: the config.h GSL's sources are compiled with for the WebAssembly predictor
 * (emscripten's libc has the C99 functions; no x86 FPU). Only the few GSL files the
 * predictor needs are built (src/wasm/CMakeLists.txt). GPL-3.0-or-later. */
#define HAVE_DECL_ACOSH 1
#define HAVE_DECL_ASINH 1
#define HAVE_DECL_ATANH 1
#define HAVE_DECL_EXPM1 1
#define HAVE_DECL_FEENABLEEXCEPT 0
#define HAVE_DECL_FESETTRAPENABLE 0
#define HAVE_DECL_FINITE 0
#define HAVE_DECL_FPRND 0
#define HAVE_DECL_FREXP 1
#define HAVE_DECL_HYPOT 1
#define HAVE_DECL_ISFINITE 1
#define HAVE_DECL_ISINF 1
#define HAVE_DECL_ISNAN 1
#define HAVE_DECL_LDEXP 1
#define HAVE_DECL_LOG1P 1
#define HAVE_IEEE_COMPARISONS 1
#define HAVE_IEEE_DENORMALS 1
#define HAVE_C99_INLINE 1
#define HAVE_MEMCPY 1
#define HAVE_MEMMOVE 1
#define HAVE_VPRINTF 1
#define STDC_HEADERS 1
#define RELEASED 1
#define RETURN_IF_NULL(x)                                                                          \
    if (!x) {                                                                                      \
        return;                                                                                    \
    }
